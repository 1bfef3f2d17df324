#pragma once
// Sufficient conditions of eq. (8) for the super-twisting law (eq. 7) to reach s = s' = 0 in finite
// time, for a sliding variable with relative degree one:
//
//   s'' = phi(t,s) + gamma(t,s)*u',   |phi| <= Phi,   0 < Gamma_m <= gamma <= Gamma_M
//   W > Phi/Gamma_m,   lambda^2 >= 4*Phi*Gamma_M*(W + Phi) / (Gamma_m^3*(W - Phi)),   0 < rho <= 0.5
//
// Inputs: W [1/s], lambda, rho, the bounds. Output: each verdict, W_min = Phi/Gamma_m (W must be
// strictly above it) and lambda_min for the given W. The lambda bound, as printed (after Levant
// 1993), also needs W > Phi; when Gamma_m > 1 that is stricter than W > Phi/Gamma_m, and for
// W <= Phi lambda_min is +inf. Phi = 0 (no perturbation) is a valid bound.
#include "control/scalar.h"

namespace smc::control {

struct SuperTwistingBounds {
  real_t Phi;      ///< bound on |phi|, same units as s''
  real_t Gamma_m;  ///< lower bound on gamma, > 0
  real_t Gamma_M;  ///< upper bound on gamma, >= Gamma_m
};

enum class GainCheckReason : unsigned char {
  ok,                    ///< all three conditions hold
  gains_insufficient,    ///< bounds valid; see W_ok, lambda_ok, rho_ok
  bounds_not_finite,     ///< a bound is NaN or infinite
  phi_negative,          ///< Phi < 0
  gamma_not_positive,    ///< Gamma_m <= 0 or Gamma_M <= 0
  gamma_m_above_gamma_M  ///< Gamma_m > Gamma_M
};

struct GainCheck {
  bool W_ok;
  bool lambda_ok;
  bool rho_ok;
  bool ok;
  real_t W_min;       ///< Phi/Gamma_m; NaN when the bounds are invalid
  real_t lambda_min;  ///< for the given W; +inf when W <= Phi; NaN when the bounds are invalid
  GainCheckReason reason;
};

GainCheck check_super_twisting_gains(real_t W, real_t lambda, real_t rho,
                                     const SuperTwistingBounds& b) noexcept;

/// A short text for a reason, e.g. "Gamma_m is above Gamma_M".
const char* describe(GainCheckReason reason) noexcept;

}  // namespace smc::control
