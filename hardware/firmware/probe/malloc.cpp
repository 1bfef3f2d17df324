// Probe of the no-heap link check: a static constructor calls malloc. The link must fail with an
// undefined reference to __wrap_malloc (--wrap=malloc, no_heap.cmake).
#include <cstdlib>

namespace {
void* volatile g_escape;  // the result escapes: the call cannot be optimised away
struct Probe {
  Probe() noexcept { g_escape = std::malloc(16); }
} g_probe;
}  // namespace
