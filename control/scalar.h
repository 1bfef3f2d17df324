#pragma once
// The scalar type of the target code. Everything in control/ is written against `real_t`
// (or is a template on the scalar) so the same equations build in double on the desktop and
// in float on a single-precision FPU; this is the one place that chooses.
//
// Input: the macro SMC_REAL_T_FLOAT (defined by the firmware build, hardware/firmware/): float.
// Without it: double (the desktop build, the simulation and smc-target).
namespace smc::control {
#ifdef SMC_REAL_T_FLOAT
using real_t = float;
#else
using real_t = double;
#endif
}  // namespace smc::control
