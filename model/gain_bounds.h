#pragma once
// Bounds Phi, Gamma_m, Gamma_M of eq. 8 estimated from a scenario, for the super-twisting law on
// s = omega_err + beta*theta_err with i*_qse = u_max*u and an ideal current loop (Te = Kt i*_qse):
//
//   s'' = gamma u' + phi,   gamma = Kt u_max / J,   Kt = (3/2) p (Lm^2/Lr) i*_dse (p: 1 with
//   torque_includes_p = 0, as the plant; model/machine.h torque_constant_N_m_per_A)
//   phi = -alpha_ref' + beta (omega' - alpha_ref) - (T_fric' + T_load')/J
//
// |phi| is bounded term by term over the reference: its jerk, beta*max|alpha_ref|, the load's rate
// (ramp and ripple), viscous and windage friction along the reference, and - separately, because it
// grows as 1/delta_fric - the Coulomb and static friction across a speed reversal. gamma gets a
// relative uncertainty band (the controller's Kt is not the plant's exactly).
#include "control/gain_check.h"
#include "model/scenario.h"

namespace smc::model {

struct PhiBreakdown {
  double reference_jerk = 0;        ///< max |d alpha_ref / dt| where alpha_ref is continuous [rad/s^3]
  double reference_accel_jump = 0;  ///< largest jump of alpha_ref [rad/s^2]: phi is an impulse there
  double beta_accel = 0;            ///< beta * max |alpha_ref|                  [rad/s^3]
  double load_rate = 0;             ///< max |dT_load/dt| / J                    [rad/s^3]
  double smooth_friction = 0;       ///< max |(Fv + 2 Fw |w|) alpha_ref| / J     [rad/s^3]
  double coulomb_reversal = 0;      ///< (Fc + Fs)/delta_fric * max|alpha_ref| / J at a reversal [rad/s^3]
  double without_coulomb() const { return reference_jerk + beta_accel + load_rate + smooth_friction; }
  double total() const { return without_coulomb() + coulomb_reversal; }
};

struct GainBounds {
  PhiBreakdown phi;
  double Kt_N_m_per_A = 0;
  double gamma_nominal = 0;  ///< Kt u_max / J  [rad/s^2 per unit u]
  double Gamma_m = 0, Gamma_M = 0;
};

GainBounds estimate_gain_bounds(const Scenario& s, double gamma_uncertainty = 0.1);

}  // namespace smc::model
