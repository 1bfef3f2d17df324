#pragma once
// Super-twisting (2-sliding) law, eqs. (7) and (12), in normalised units u (judgement 4):
//
//   u  = u1 + u2
//   u2 = -lambda*|s|^rho*sgn(s)            for |s| <= s0
//      = -lambda*s0^rho*sgn(s)             for |s| >  s0
//   du1/dt = -u           if |u| > 1       (eq. 7 only)
//          = -W*sgn(s)    otherwise        (eq. 12: always)
//
// Inputs: s [rad/s], gains, dt_s. State: u1 (forward Euler over dt_s). Output: u (dimensionless);
// the caller scales i*_qse = u_max*u. u is continuous in time (u1 is an integral, u2 is continuous
// in s), which is why the law does not chatter.
#include <cmath>
#include <type_traits>

#include "control/fast_exp.h"

#include "control/scalar.h"
#include "control/sliding_surface.h"

namespace smc::control {

struct SuperTwistingGains {
  real_t W_per_s;
  real_t lambda;
  real_t rho;
  real_t s0_rad_per_s;  ///< +inf: the |s| > s0 clause never applies
  bool eq12;            ///< true: eq. 12 (no |u| > 1 clause)
};

/// One sample: returns u from the current u1, then advances u1 to the next sample.
inline real_t super_twisting_step(const SuperTwistingGains& g, real_t& u1, real_t s_rad_per_s,
                                  real_t dt_s) noexcept {
  const real_t abs_s = std::abs(s_rad_per_s);
  // Beyond s0 the proportional term stops growing (eq. 7); s0 = inf keeps |s|^rho everywhere.
  const real_t mag = abs_s > g.s0_rad_per_s ? g.s0_rad_per_s : abs_s;
  // rho = 0.5 is the paper's value and the bound of eq. 8: sqrt is exact there and far cheaper. In
  // double, other rho as exp(rho log|s|) without pow's call (control/fast_exp.h; rho = 1: |s|).
  real_t root;
  if (g.rho == real_t(0.5))
    root = std::sqrt(mag);
  else if constexpr (std::is_same_v<real_t, double>)
    root = g.rho == real_t(1) ? mag : pow_positive(mag, g.rho);
  else
    root = std::pow(mag, g.rho);
  const real_t u2 = -g.lambda * root * sgn(s_rad_per_s);
  const real_t u = u1 + u2;
  // The |u| > 1 clause lets u1 decay towards the admissible range instead of winding up.
  const real_t du1 = (!g.eq12 && std::abs(u) > real_t(1)) ? -u : -g.W_per_s * sgn(s_rad_per_s);
  if (dt_s > real_t(0)) u1 += du1 * dt_s;
  return u;
}

}  // namespace smc::control
