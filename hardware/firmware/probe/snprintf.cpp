// Probe of the no-printf link check: a static constructor formats with snprintf. The link must fail
// with an undefined reference to __wrap_snprintf (--wrap=snprintf, no_heap.cmake).
#include <cstdio>

namespace {
char g_text[16];
volatile int g_value = 42;
struct Probe {
  Probe() noexcept { std::snprintf(g_text, sizeof g_text, "%d", g_value); }
} g_probe;
}  // namespace
