#include "control/gain_check.h"

#include <cmath>
#include <limits>

namespace smc::control {

namespace {

GainCheckReason bounds_reason(const SuperTwistingBounds& b) noexcept {
  if (!std::isfinite(b.Phi) || !std::isfinite(b.Gamma_m) || !std::isfinite(b.Gamma_M))
    return GainCheckReason::bounds_not_finite;
  if (b.Phi < real_t(0)) return GainCheckReason::phi_negative;
  if (b.Gamma_m <= real_t(0) || b.Gamma_M <= real_t(0)) return GainCheckReason::gamma_not_positive;
  if (b.Gamma_m > b.Gamma_M) return GainCheckReason::gamma_m_above_gamma_M;
  return GainCheckReason::ok;
}

}  // namespace

GainCheck check_super_twisting_gains(real_t W, real_t lambda, real_t rho,
                                     const SuperTwistingBounds& b) noexcept {
  GainCheck c{};
  // rho's condition does not depend on the bounds, so it is reported even when they are invalid.
  c.rho_ok = rho > real_t(0) && rho <= real_t(0.5);
  c.reason = bounds_reason(b);
  if (c.reason != GainCheckReason::ok) {
    c.W_min = c.lambda_min = std::numeric_limits<real_t>::quiet_NaN();
    return c;
  }
  c.W_min = b.Phi / b.Gamma_m;
  c.W_ok = W > c.W_min && std::isfinite(W);
  if (W > b.Phi && std::isfinite(W)) {
    const real_t g3 = b.Gamma_m * b.Gamma_m * b.Gamma_m;
    c.lambda_min = std::sqrt(real_t(4) * b.Phi * b.Gamma_M * (W + b.Phi) / (g3 * (W - b.Phi)));
  } else {
    c.lambda_min = std::numeric_limits<real_t>::infinity();
  }
  // lambda > 0 as well: with Phi = 0 the bound is 0, but a zero lambda is no super-twisting.
  c.lambda_ok = lambda > real_t(0) && std::isfinite(lambda) && lambda >= c.lambda_min;
  c.ok = c.W_ok && c.lambda_ok && c.rho_ok;
  c.reason = c.ok ? GainCheckReason::ok : GainCheckReason::gains_insufficient;
  return c;
}

const char* describe(GainCheckReason reason) noexcept {
  switch (reason) {
    case GainCheckReason::ok:
      return "the gains satisfy eq. 8";
    case GainCheckReason::gains_insufficient:
      return "the gains do not satisfy eq. 8";
    case GainCheckReason::bounds_not_finite:
      return "a bound is not a finite number";
    case GainCheckReason::phi_negative:
      return "Phi is negative";
    case GainCheckReason::gamma_not_positive:
      return "Gamma_m and Gamma_M must be positive";
    case GainCheckReason::gamma_m_above_gamma_M:
      return "Gamma_m is above Gamma_M";
  }
  return "invalid reason";
}

}  // namespace smc::control
