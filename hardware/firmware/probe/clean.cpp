// The control of the probes: a static constructor that uses only what the firmware may (memcpy into
// static storage). Its image must link and pass the post-link check, so a failing probe fails for its
// forbidden symbol and not for the way probes are built.
#include <cstring>

namespace {
char g_text[16];
const char* volatile g_source = "clean";
struct Probe {
  Probe() noexcept { std::memcpy(g_text, g_source, 6); }
} g_probe;
}  // namespace
