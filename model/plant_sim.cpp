#include "model/plant_sim.h"

#include <cmath>
#include <cstdio>

namespace smc::model {

double stiff_mode_magnitude_per_s(const PlantParams& p) {
  if (std::isfinite(p.R_c_Ohm)) return p.R_c_Ohm * (1.0 / p.L_m_H + 1.0 / p.L_ls_H + 1.0 / p.L_lr_H);
  const double Ls = p.L_ls_H + p.L_m_H;
  const double Lr = p.L_lr_H + p.L_m_H;
  const double sigma = 1.0 - p.L_m_H * p.L_m_H / (Ls * Lr);
  return p.R_s_Ohm / (sigma * Ls) + effective_rotor_resistance_Ohm(p) / (sigma * Lr);
}

double max_stable_step_s(const PlantParams& p, Method m) {
  return stability_bound(m) / stiff_mode_magnitude_per_s(p);
}

PlantSimulator::PlantSimulator(const PlantParams& params, IntegratorSettings settings, double J_added_kg_m2,
                               bool lock_speed)
    : params_(params), settings_(settings), c_(plant_constants<double>(params_, J_added_kg_m2, lock_speed)) {
  c_.params = &params_;  // the copy owned here, not the caller's
}

std::optional<SimFault> check_plant_state(const PlantState<double>& x, double t_s) {
  struct Item {
    const char* name;
    double value;
    double bound;
    const char* unit;
  };
  const Item items[] = {
      {"i_ds_A", x.i.i_ds_A, kCurrentBound_A, "A"},
      {"i_qs_A", x.i.i_qs_A, kCurrentBound_A, "A"},
      {"i_dr_A", x.i.i_dr_A, kCurrentBound_A, "A"},
      {"i_qr_A", x.i.i_qr_A, kCurrentBound_A, "A"},
      {"i_dm_A", x.i.i_dm_A, kCurrentBound_A, "A"},
      {"i_qm_A", x.i.i_qm_A, kCurrentBound_A, "A"},
      {"omega_r_rad_per_s", x.omega_r_rad_per_s, kSpeedBound_rad_per_s, "rad/s"},
      {"theta_r_rad", x.theta_r_rad, 1e12, "rad"},
  };
  for (const auto& it : items) {
    if (std::isfinite(it.value) && std::abs(it.value) <= it.bound) continue;
    SimFault f;
    f.t_s = t_s;
    f.variable = it.name;
    f.value = it.value;
    char buf[300];
    const int n = std::snprintf(
        buf, sizeof buf, "simulation diverged at t = %.6g s: %s = %g (%s, bound %g %s)", t_s, it.name,
        it.value, std::isfinite(it.value) ? "out of bounds" : "not finite", it.bound, it.unit);
    f.message.assign(buf, static_cast<std::size_t>(n > 0 ? n : 0));
    return f;
  }
  return std::nullopt;
}

std::optional<SimFault> PlantSimulator::check(const PlantState<double>& x) const {
  auto f = check_plant_state(x, t_s_);
  if (!f) return f;
  const double h_lim = max_stable_step_s(params_, settings_.method);
  if (settings_.max_step_s > h_lim) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "; the step %.3g us exceeds the %s stability limit of about %.3g us",
                  settings_.max_step_s * 1e6, settings_.method == Method::rk4 ? "RK4" : "Heun", h_lim * 1e6);
    f->message += buf;
  }
  return f;
}

long PlantSimulator::substeps(double dt_s) const {
  const auto n = static_cast<long>(std::ceil(dt_s / settings_.max_step_s - 1e-9));
  return n < 1 ? 1 : n;
}

std::vector<std::string> validate_plant(const PlantParams& p) {
  auto errors = validate_params(plant_param_table(), p);
  if (p.stribeck_alt != 0.0 && !(p.F_st > 0.0))
    errors.push_back("F_st (Fst) must be above 0 rad/s when stribeck_alt = 1 (it divides the speed)");
  return errors;
}

}  // namespace smc::model
