#pragma once
// The scalar type of the target code. Everything in control/ is written against `real_t`
// (or is a template on the scalar) so the same equations build in double on the desktop and
// in float on a single-precision FPU; change it here, nowhere else.
namespace smc::control {
using real_t = double;
}  // namespace smc::control
