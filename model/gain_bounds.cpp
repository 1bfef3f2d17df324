#include "model/gain_bounds.h"

#include <cmath>
#include <numbers>

#include "model/machine.h"

namespace smc::model {

GainBounds estimate_gain_bounds(const Scenario& s, double gamma_uncertainty) {
  GainBounds b;
  const auto& p = s.plant;
  b.Kt_N_m_per_A = torque_constant_N_m_per_A(p, static_cast<double>(s.drive.i_dse_ref_A));
  const double J = p.J_kg_m2 + s.load.J_added_kg_m2;
  b.gamma_nominal = b.Kt_N_m_per_A * static_cast<double>(s.gains.hosm_u_max_A) / J;
  b.Gamma_m = b.gamma_nominal * (1.0 - gamma_uncertainty);
  b.Gamma_M = b.gamma_nominal * (1.0 + gamma_uncertainty);

  // Sweep the reference; jerk by a central difference of the acceleration, and acceleration jumps
  // (cos1 at t = 0 and T) told apart: for a jump, doubling the difference span does not double it.
  const double T = s.sim.duration_s;
  const double dt = 1e-4, eps = 1e-6;
  const control::ReferenceTable view =
      s.reference_table ? s.reference_table->view() : control::ReferenceTable{};
  const auto* table = s.reference_table ? &view : nullptr;
  const auto alpha = [&](double t) {
    return static_cast<double>(
        control::reference_at(s.reference, table, static_cast<control::real_t>(t)).alpha_rad_per_s2);
  };
  double a_max = 0, jerk_max = 0, jump_max = 0, fr_max = 0;
  for (double t = 0; t <= T; t += dt) {
    const auto r = control::reference_at(s.reference, table, static_cast<control::real_t>(t));
    const double a = r.alpha_rad_per_s2, w = r.omega_rad_per_s;
    const double d1 = alpha(t + eps) - alpha(t - eps);
    const double d2 = alpha(t + 2 * eps) - alpha(t - 2 * eps);
    if (std::abs(d1) > 1e-9 && std::abs(d2) < 1.5 * std::abs(d1))
      jump_max = std::max(jump_max, std::abs(d1));
    else
      jerk_max = std::max(jerk_max, std::abs(d1) / (2 * eps));
    a_max = std::max(a_max, std::abs(a));
    if (p.friction_enabled != 0.0)
      fr_max =
          std::max(fr_max, std::abs((p.F_v_N_m_s_per_rad + 2.0 * p.F_w_N_m_s2_per_rad2 * std::abs(w)) * a));
  }
  b.phi.reference_jerk = jerk_max;
  b.phi.reference_accel_jump = jump_max;
  b.phi.beta_accel = static_cast<double>(s.gains.hosm_beta_per_s) * a_max;
  b.phi.smooth_friction = fr_max / J;
  if (p.friction_enabled != 0.0)
    b.phi.coulomb_reversal = (p.F_c_N_m + p.F_s_N_m) / p.delta_fric_rad_per_s * a_max / J;
  const auto cond = load_condition(s.load);
  if (cond == LoadCondition::dc_load) {
    const double ripple =
        std::abs(s.load.T0_N_m) * s.load.ripple_ratio * 2.0 * std::numbers::pi * s.load.ripple_Hz;
    const double ramp = s.load.ramp_duration_s > 0 ? std::abs(s.load.T0_N_m) / s.load.ramp_duration_s : 0.0;
    b.phi.load_rate = (ripple + ramp) / J;
  }
  return b;
}

}  // namespace smc::model
