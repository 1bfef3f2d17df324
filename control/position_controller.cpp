#include "control/position_controller.h"

#include <cmath>

#include "control/ppi.h"
#include "control/sliding_surface.h"
#include "control/super_twisting.h"
#include "control/switching_laws.h"

namespace smc::control {

namespace {

// The registry's law expressions (SMC_CONTROLLERS), each over g, st, in, s and dt_s.
real_t raw_command_A(ControllerKind kind, const ControllerGains& g, PositionControllerState& st,
                     const PositionControllerIn& in, real_t s, real_t dt_s) noexcept {
#define SMC_CONTROLLER_CASE(id, name, beta, bound, paper, law) \
  case ControllerKind::id:                                     \
    return law;
  switch (kind) { SMC_CONTROLLERS(SMC_CONTROLLER_CASE) }
#undef SMC_CONTROLLER_CASE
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
