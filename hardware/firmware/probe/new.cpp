// Probe of the no-heap link check: a static constructor uses operator new. The link must fail with an
// undefined reference to __wrap__Znwj (--wrap=_Znwj, no_heap.cmake).
namespace {
int* volatile g_escape;
struct Probe {
  Probe() noexcept { g_escape = new int(3); }
} g_probe;
}  // namespace
