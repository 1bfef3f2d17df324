#pragma once
// The outer (position) controller of the vector-controlled drive: one step of the selected law.
//
// Inputs: theta_ref, omega_ref, theta, omega [rad, rad/s]; the kind; the gains; dt_s (the caller's
// sample period, never a clock read). Output: i*_qse [A], limited to +-i_q_limit_A, the sliding
// variable s = omega_err + beta*theta_err of eq. (9) with the kind's beta, and whether the limit cut.
//
// Which law and which beta each kind uses is its registry entry (control/controller_params.h,
// SMC_CONTROLLERS); the laws are in super_twisting.h (hosm, eqs. 7/12), switching_laws.h (the
// first-order laws) and ppi.h (nested P/PI with anti-windup, judgement 7).
//
// State holds every law's memory; only the selected law's part advances. Call reset() when
// switching kinds or after a fault. No heap, no exceptions. A non-finite input gives 0 A with
// `saturated` set and leaves the state untouched.
#include "control/controller_params.h"
#include "control/scalar.h"

namespace smc::control {

struct PositionControllerIn {
  real_t theta_ref_rad;
  real_t omega_ref_rad_per_s;
  real_t theta_rad;
  real_t omega_rad_per_s;
};

struct PositionControllerOut {
  real_t i_qse_ref_A;
  real_t s_rad_per_s;
  bool saturated;  ///< the raw command was beyond +-i_q_limit_A, or an input was not finite
};

struct PositionControllerState {
  real_t hosm_u1 = real_t(0);           ///< super-twisting integral term u1, normalised (eq. 7)
  real_t ppi_integral_rad = real_t(0);  ///< integral of omega* - omega
  real_t lpf_y_A = real_t(0);           ///< low-pass-filtered switching output
};

void reset(PositionControllerState& state) noexcept;

PositionControllerOut position_controller_step(ControllerKind kind, const ControllerGains& gains,
                                               PositionControllerState& state, const PositionControllerIn& in,
                                               real_t dt_s) noexcept;

}  // namespace smc::control
