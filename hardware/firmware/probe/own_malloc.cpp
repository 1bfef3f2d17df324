// Probe of the post-link symbol check: a home-made malloc defined and used in one object file, which
// --wrap cannot see (it rewrites undefined references only). The link succeeds; the nm check in
// post_link.cmake must then fail the build and delete the ELF.
#include <cstddef>

extern "C" void* malloc(std::size_t size) noexcept;

namespace {
alignas(8) unsigned char g_pool[64];
void* volatile g_escape;
struct Probe {
  Probe() noexcept { g_escape = malloc(16); }
} g_probe;
}  // namespace

// Not inlined, so the ELF keeps the symbol the check must find.
extern "C" __attribute__((noinline)) void* malloc(std::size_t size) noexcept {
  return size <= sizeof g_pool ? g_pool : nullptr;
}
