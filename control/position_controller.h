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
#include <cmath>

#include "control/controller_params.h"
#include "control/ppi.h"
#include "control/scalar.h"
#include "control/sliding_surface.h"
#include "control/super_twisting.h"
#include "control/switching_laws.h"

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

namespace position_controller_detail {

// The registry's law expressions (SMC_CONTROLLERS), each over g, st, in, s and dt_s.
inline real_t raw_command_A(ControllerKind kind, const ControllerGains& g, PositionControllerState& st,
                            const PositionControllerIn& in, real_t s, real_t dt_s) noexcept {
#define SMC_CONTROLLER_CASE(id, name, beta, bound, paper, law) \
  case ControllerKind::id:                                     \
    return law;
  switch (kind) { SMC_CONTROLLERS(SMC_CONTROLLER_CASE) }
#undef SMC_CONTROLLER_CASE
  return real_t(0);
}

}  // namespace position_controller_detail

// Inline: the simulation calls it 5000 times per simulated second and inlines it into its tick.
inline PositionControllerOut position_controller_step(ControllerKind kind, const ControllerGains& gains,
                                                      PositionControllerState& state,
                                                      const PositionControllerIn& in, real_t dt_s) noexcept {
  using position_controller_detail::raw_command_A;
  const TrackingErrors e =
      tracking_errors(in.theta_ref_rad, in.omega_ref_rad_per_s, in.theta_rad, in.omega_rad_per_s);
  const real_t s = sliding_variable(e, sliding_beta_per_s(kind, gains));
  // A non-finite input (a failed sensor) gives 0 A, flagged, and leaves every state as it was: the
  // current loop never sees NaN and no integrator is poisoned.
  if (!std::isfinite(s)) return {real_t(0), s, true};
  const real_t raw = raw_command_A(kind, gains, state, in, s, dt_s);
  const real_t lim = gains.i_q_limit_A;
  if (std::isnan(raw)) return {real_t(0), s, true};  // e.g. a NaN gain set in a debugger
  if (raw > lim) return {lim, s, true};
  if (raw < -lim) return {-lim, s, true};
  return {raw, s, false};
}

}  // namespace smc::control
