#include "control/position_controller.h"

#include <cmath>

#include "control/ppi.h"
#include "control/sliding_surface.h"
#include "control/super_twisting.h"
#include "control/switching_laws.h"

namespace smc::control {

namespace {

real_t raw_command_A(ControllerKind kind, const ControllerGains& g, PositionControllerState& st,
                     const PositionControllerIn& in, real_t s, real_t dt_s) noexcept {
  switch (kind) {
    case ControllerKind::hosm: {
      const SuperTwistingGains stg{g.hosm_W, g.hosm_lambda, g.hosm_rho, g.hosm_s0_rad_per_s,
                                   g.hosm_form != real_t(0)};
      return g.hosm_u_max_A * super_twisting_step(stg, st.hosm_u1, s, dt_s);
    }
    case ControllerKind::sgn:
      return signum_law(s, g.sgn_k_A);
    case ControllerKind::slotine:
      return slotine_law(s, g.slot_k_A, g.slot_phi_rad_per_s);
    case ControllerKind::ppi: {
      const PpiGains pg{g.ppi_KPP_per_s, g.ppi_KPS_A_s_per_rad, g.ppi_KIS_A_per_rad,
                        g.ppi_speed_ff != real_t(0)};
      return ppi_step(pg, st.ppi_integral_rad, in.theta_ref_rad, in.omega_ref_rad_per_s, in.theta_rad,
                      in.omega_rad_per_s, g.i_q_limit_A, dt_s);
    }
    case ControllerKind::sigmoid:
      return sigmoid_law(s, g.sigmoid_k_A, g.sigmoid_delta_rad_per_s);
    case ControllerKind::lpf_sgn:
      return lpf_switching_step(st.lpf_y_A, s, g.lpf_k_A, g.lpf_cutoff_Hz, dt_s);
    case ControllerKind::reaching_law:
      return reaching_law(s, g.rl_KL_A_s_per_rad, g.rl_U_A);
  }
  return real_t(0);
}

}  // namespace

void reset(PositionControllerState& state) noexcept {
  state = PositionControllerState{};
}

PositionControllerOut position_controller_step(ControllerKind kind, const ControllerGains& gains,
                                               PositionControllerState& state, const PositionControllerIn& in,
                                               real_t dt_s) noexcept {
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
