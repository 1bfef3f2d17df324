#include "model/experiments.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "control/transforms.h"

namespace smc::model {

PlantInput<double> three_phase_supply(const SupplySettings& s, double t_s) {
  const double v_pk = s.line_voltage_V_rms * std::sqrt(2.0 / 3.0);
  const double w = 2.0 * std::numbers::pi * s.frequency_Hz;
  return {v_pk * std::cos(w * t_s), v_pk * std::sin(w * t_s), 0.0};
}

std::variant<DolSummary, SimFault> run_dol(const PlantParams& p, const DolSettings& s, const DolSink& sink) {
  PlantSimulator sim(p, s.integrator, s.J_added_kg_m2);
  DolSummary sum;
  sum.synchronous_speed_rad_per_s = 2.0 * std::numbers::pi * s.supply.frequency_Hz / p.pole_pairs;
  const auto n_out = std::lround(s.duration_s / s.output_interval_s);

  auto emit = [&](double t) {
    const auto& x = sim.state();
    const auto abc = control::inverse_clarke(control::DQ<double>{x.i.i_ds_A, x.i.i_qs_A});
    const double Te = sim.torque_N_m();
    sum.peak_torque_N_m = std::max(sum.peak_torque_N_m, std::abs(Te));
    sum.peak_current_A = std::max({sum.peak_current_A, std::abs(abc.a), std::abs(abc.b), std::abs(abc.c)});
    if (!sum.time_to_95pct_sync_s && x.omega_r_rad_per_s >= 0.95 * sum.synchronous_speed_rad_per_s)
      sum.time_to_95pct_sync_s = t;
    if (sink) sink(DolSample{t, x, abc.a, abc.b, abc.c, Te});
  };

  emit(0.0);
  for (long k = 1; k <= n_out; ++k) {
    // The supply is continuous, so it is evaluated at the integrator's own stage times.
    const auto supply = [&s](double t) {
      PlantInput<double> u = three_phase_supply(s.supply, t);
      u.T_load_N_m = s.load_torque_N_m;
      return u;
    };
    if (auto fault = sim.advance_with(s.output_interval_s, supply)) return *fault;
    emit(static_cast<double>(k) * s.output_interval_s);
  }
  sum.final_speed_rad_per_s = sim.state().omega_r_rad_per_s;
  sum.simulated_s = static_cast<double>(n_out) * s.output_interval_s;
  return sum;
}

std::variant<SteadyStateResult, SimFault> run_locked_steady_state(const PlantParams& p,
                                                                  const SupplySettings& s, double slip,
                                                                  IntegratorSettings integrator) {
  PlantSimulator sim(p, integrator, 0.0, /*lock_speed=*/true);
  const double w_sync = 2.0 * std::numbers::pi * s.frequency_Hz / p.pole_pairs;
  PlantState<double> x0;
  x0.omega_r_rad_per_s = (1.0 - slip) * w_sync;
  sim.set_state(x0);

  const double period = 1.0 / s.frequency_Hz;
  const int steps_per_period = std::max(20, static_cast<int>(std::ceil(period / integrator.max_step_s)));
  const double h = period / steps_per_period;
  // Settle for many rotor time constants (Lr/Rr is at most ~0.1 s for this class of machine).
  const auto& mc = sim.constants().machine;
  const double tau_r = (mc.L_lr_H + mc.L_m_H) / mc.R_r_Ohm;
  const int settle_periods = static_cast<int>(std::ceil(25.0 * std::max(tau_r, 0.02) / period));
  const int avg_periods = 5;

  double sum_T = 0, sum_i2 = 0, sum_p = 0, sum_core = 0;
  long n = 0;
  const auto supply = [&s](double t) { return three_phase_supply(s, t); };
  for (int per = 0; per < settle_periods + avg_periods; ++per) {
    for (int j = 0; j < steps_per_period; ++j) {
      if (auto fault = sim.advance_with(h, supply)) return *fault;
      if (per < settle_periods) continue;
      const auto& c = sim.state().i;
      const PlantInput<double> ue = three_phase_supply(s, sim.time_s());
      sum_T += sim.torque_N_m();
      sum_i2 += c.i_ds_A * c.i_ds_A + c.i_qs_A * c.i_qs_A;
      sum_p += 1.5 * (ue.v_ds_V * c.i_ds_A + ue.v_qs_V * c.i_qs_A);
      if (mc.core_loss) {
        const double icd = c.i_ds_A + c.i_dr_A - c.i_dm_A;
        const double icq = c.i_qs_A + c.i_qr_A - c.i_qm_A;
        sum_core += 1.5 * mc.R_c_Ohm * (icd * icd + icq * icq);
      }
      ++n;
    }
  }
  SteadyStateResult r{};
  r.slip = slip;
  r.omega_r_rad_per_s = x0.omega_r_rad_per_s;
  r.torque_N_m = sum_T / static_cast<double>(n);
  // |i_s| is the phase peak (amplitude-invariant); rms = peak / sqrt(2).
  r.stator_current_A_rms = std::sqrt(sum_i2 / static_cast<double>(n) / 2.0);
  r.input_power_W = sum_p / static_cast<double>(n);
  r.core_loss_W = sum_core / static_cast<double>(n);
  const double s_apparent = 3.0 * (s.line_voltage_V_rms / std::sqrt(3.0)) * r.stator_current_A_rms;
  r.power_factor = s_apparent > 0 ? r.input_power_W / s_apparent : 0.0;
  return r;
}

}  // namespace smc::model
