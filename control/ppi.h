#pragma once
// Fixed-gain nested PPI position controller (spec section 5): P position loop, PI speed loop.
//
//   omega* = KPP*(theta_ref - theta) [+ omega_ref with feed-forward; off in the paper, judgement 7]
//   e      = omega* - omega
//   i*     = KPS*e + KIS*integral(e dt)
//
// Inputs: references and measurements, gains, the current limit, dt_s. State: integral(e dt) [rad].
// Output: the unlimited i* [A]. Anti-windup by conditional integration: the integral is not
// advanced when doing so would leave the output beyond the limit in the direction e pushes, so
// it holds while saturated and starts unwinding as soon as e changes sign.
#include <cmath>

#include "control/scalar.h"

namespace smc::control {

struct PpiGains {
  real_t KPP_per_s;
  real_t KPS_A_s_per_rad;
  real_t KIS_A_per_rad;
  bool speed_ff;
};

inline real_t ppi_step(const PpiGains& g, real_t& integral_rad, real_t theta_ref_rad,
                       real_t omega_ref_rad_per_s, real_t theta_rad, real_t omega_rad_per_s, real_t i_limit_A,
                       real_t dt_s) noexcept {
  const real_t omega_star =
      g.KPP_per_s * (theta_ref_rad - theta_rad) + (g.speed_ff ? omega_ref_rad_per_s : real_t(0));
  const real_t e = omega_star - omega_rad_per_s;
  if (dt_s > real_t(0)) {
    const real_t candidate = integral_rad + e * dt_s;
    const real_t i_candidate = g.KPS_A_s_per_rad * e + g.KIS_A_per_rad * candidate;
    const bool winds_up = std::abs(i_candidate) > i_limit_A && e * i_candidate > real_t(0);
    // A non-finite error (bad measurement) must not poison the integral for good.
    if (!winds_up && std::isfinite(candidate)) integral_rad = candidate;
  }
  return g.KPS_A_s_per_rad * e + g.KIS_A_per_rad * integral_rad;
}

}  // namespace smc::control
