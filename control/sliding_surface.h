#pragma once
// The sliding variable shared by every position controller, eq. (9):
//
//   theta_err = theta - theta_ref,  omega_err = omega - omega_ref   (measured minus reference)
//   s = omega_err + beta*theta_err                                    [rad/s]
//
// Inputs: references and measurements [rad, rad/s], the controller's beta [1/s].
// Outputs: the errors and s. Also the signum and saturation functions the laws share.
// s = 0 with beta > 0 is the stable first-order error dynamics theta_err' = -beta*theta_err.
#include <algorithm>

#include "control/controller_params.h"
#include "control/scalar.h"

namespace smc::control {

struct TrackingErrors {
  real_t theta_err_rad;
  real_t omega_err_rad_per_s;
};

constexpr TrackingErrors tracking_errors(real_t theta_ref_rad, real_t omega_ref_rad_per_s, real_t theta_rad,
                                         real_t omega_rad_per_s) noexcept {
  return {theta_rad - theta_ref_rad, omega_rad_per_s - omega_ref_rad_per_s};
}

/// s = omega_err + beta*theta_err (eq. 9).
constexpr real_t sliding_variable(const TrackingErrors& e, real_t beta_per_s) noexcept {
  return e.omega_err_rad_per_s + beta_per_s * e.theta_err_rad;
}

/// The beta of each controller's s: its registry entry's (control/controller_params.h; PPI's is KPP).
constexpr real_t sliding_beta_per_s(ControllerKind kind, const ControllerGains& g) noexcept {
  return g.*controller_info(kind).beta;
}

/// sgn(0) = 0 (eq. 13); also 0 for NaN, so a NaN s never drives a switching term.
constexpr real_t sgn(real_t x) noexcept {
  return x > real_t(0) ? real_t(1) : (x < real_t(0) ? real_t(-1) : real_t(0));
}

/// sat(x) = x for |x| <= 1, sgn(x) otherwise (eq. 14).
constexpr real_t sat(real_t x) noexcept {
  return std::clamp(x, real_t(-1), real_t(1));
}

}  // namespace smc::control
