#pragma once
// Open-loop experiments that check a machine model before the loop is closed.
//
// Direct-on-line start: a balanced three-phase sinusoidal supply of line voltage V_line [V rms] and
//   frequency f [Hz] applied at t = 0 to the machine at rest; phase-peak amplitude V_line*sqrt(2/3),
//   v_ds = Vpk cos(2 pi f t), v_qs = Vpk sin(2 pi f t). Output: samples and a summary.
// Locked-speed steady state: the same supply with the rotor held at (1 - slip) * 2 pi f / p,
//   simulated until the electrical transient has died out; output: averages over whole supply periods.
#include <functional>
#include <optional>
#include <variant>

#include "model/plant_sim.h"

namespace smc::model {

struct SupplySettings {
  double line_voltage_V_rms = 230.0;
  double frequency_Hz = 50.0;
};

struct DolSettings {
  SupplySettings supply;
  double duration_s = 1.0;
  double output_interval_s = 100e-6;  ///< one sample every interval (a multiple of the step is exact)
  double load_torque_N_m = 0.0;       ///< constant load torque
  double J_added_kg_m2 = 0.0;
  IntegratorSettings integrator;
};

struct DolSample {
  double t_s;
  PlantState<double> x;
  double i_a_A, i_b_A, i_c_A;
  double T_e_N_m;
};

struct DolSummary {
  double peak_torque_N_m = 0.0;
  double peak_current_A = 0.0;  ///< largest stator phase current magnitude (phase peak)
  std::optional<double> time_to_95pct_sync_s;
  double final_speed_rad_per_s = 0.0;
  double synchronous_speed_rad_per_s = 0.0;
  double simulated_s = 0.0;
};

using DolSink = std::function<void(const DolSample&)>;

/// Runs the DOL start; returns the summary or the fault that stopped it (samples up to the fault
/// have been delivered to the sink).
std::variant<DolSummary, SimFault> run_dol(const PlantParams& p, const DolSettings& s, const DolSink& sink);

struct SteadyStateResult {
  double slip;
  double omega_r_rad_per_s;
  double torque_N_m;  ///< mean air-gap torque
  double stator_current_A_rms;
  double input_power_W;  ///< mean (3/2)(v_ds i_ds + v_qs i_qs)
  double core_loss_W;    ///< mean (3/2) Rc |i_s + i_r - i_m|^2
  double power_factor;
};

std::variant<SteadyStateResult, SimFault> run_locked_steady_state(const PlantParams& p,
                                                                  const SupplySettings& s, double slip,
                                                                  IntegratorSettings integrator = {});

/// Supply voltage vector at time t.
PlantInput<double> three_phase_supply(const SupplySettings& s, double t_s);

}  // namespace smc::model
