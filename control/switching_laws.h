#pragma once
// The first-order sliding-mode laws on s (eq. 9), each returning i*_qse [A] before the current limit:
//
//   signum, eq. (13):            i = -k*sgn(s)                  sgn(0) = 0
//   Slotine, eq. (14):           i = -k*sat(s/phi)              boundary layer of width phi
//   sigmoid:                     i = -k*s/(|s| + delta)
//   reaching law:                i = -(K_L*s + U*sgn(s))
//   tanh:                        i = -k*tanh(s/phi)             smooth sgn, slope k/phi at s = 0
//   low-pass-filtered switching: y += a*(-k*sgn(s) - y),  a = 1 - exp(-2*pi*f_c*dt),  i = y
//
// Sigmoid, reaching law, filtered switching and tanh are the chattering remedies named in the paper's
// introduction. Minus signs because the errors are measured minus reference (judgement 6). Only the filtered
// law has state (y [A]).
#include <cmath>
#include <numbers>

#include "control/scalar.h"
#include "control/sliding_surface.h"

namespace smc::control {

constexpr real_t signum_law(real_t s_rad_per_s, real_t k_A) noexcept {
  return -k_A * sgn(s_rad_per_s);
}

constexpr real_t slotine_law(real_t s_rad_per_s, real_t k_A, real_t phi_rad_per_s) noexcept {
  return -k_A * sat(s_rad_per_s / phi_rad_per_s);
}

inline real_t sigmoid_law(real_t s_rad_per_s, real_t k_A, real_t delta_rad_per_s) noexcept {
  return -k_A * s_rad_per_s / (std::abs(s_rad_per_s) + delta_rad_per_s);
}

inline real_t tanh_law(real_t s_rad_per_s, real_t k_A, real_t phi_rad_per_s) noexcept {
  return -k_A * std::tanh(s_rad_per_s / phi_rad_per_s);
}

constexpr real_t reaching_law(real_t s_rad_per_s, real_t K_L_A_s_per_rad, real_t U_A) noexcept {
  return -(K_L_A_s_per_rad * s_rad_per_s + U_A * sgn(s_rad_per_s));
}

/// Advances the filter state y_A by one sample and returns it. The exact discretisation of
/// y' = 2*pi*f_c*(x - y) for x held over dt: stable for any f_c*dt, and a = 0 when dt_s <= 0.
inline real_t lpf_switching_step(real_t& y_A, real_t s_rad_per_s, real_t k_A, real_t cutoff_Hz,
                                 real_t dt_s) noexcept {
  if (dt_s > real_t(0)) {
    const real_t a = real_t(1) - std::exp(-real_t(2) * std::numbers::pi_v<real_t> * cutoff_Hz * dt_s);
    y_A += a * (signum_law(s_rad_per_s, k_A) - y_A);
  }
  return y_A;
}

}  // namespace smc::control
