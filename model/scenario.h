#pragma once
// A scenario: machine + drive + controller with gains + reference + load condition + sensors +
// rates + duration - everything a closed-loop run needs, and nothing else. Its file form is
// scenario_io.h; validation lists every problem with the parameter's name and range.
#include <optional>
#include <string>
#include <vector>

#include "control/controller_params.h"
#include "control/drive_params.h"
#include "control/excitation.h"
#include "control/ident_sequence.h"
#include "control/reference.h"
#include "model/inverter.h"
#include "model/load.h"
#include "model/plant_params.h"
#include "model/reference_table.h"
#include "model/sensors.h"

namespace smc::model {

enum class PlantIntegration { exact = 0, rk4 = 1 };
inline constexpr const char* kPlantIntegrationNameList[] = {"exact", "rk4"};
inline constexpr control::ParamNames kPlantIntegrationNames{kPlantIntegrationNameList, 2};

// X(field, symbol, unit, default, min, max, min_inclusive, max_inclusive, integer, help)
#define SMC_SIM_PARAMS(X)                                                                                 \
  X(duration_s, "T_run", "s", 2.0, 0.0, 600.0, false, true, false, "Run length from t = 0 (spec 6: 2 s)") \
  X(integration, "integration", "-", 0.0, 0.0, 1.0, true, true, kPlantIntegrationNames,                   \
    "0: exact discretisation per current-loop period (fast, default); 1: RK4 with rk4_step_s")            \
  X(rk4_step_s, "h_rk4", "s", 1e-6, 1e-8, 20e-6, true, true, false,                                       \
    "RK4 step for integration = 1 and for the PWM inverter; RK4 is stable below ~21 us")                  \
  X(output_divider, "N_out", "-", 1.0, 1.0, 1e6, true, true, true,                                        \
    "Position-controller ticks per output sample (1: every tick, 5 kHz)")                                 \
  X(initially_fluxed, "fluxed", "-", 1.0, 0.0, 1.0, true, true, true,                                     \
    "1: start at rest with the rotor flux built up (i_ds = i*_dse), as a drive is before a test")         \
  X(estimates_follow_plant, "hats = plant", "-", 1.0, 0.0, 1.0, true, true, true,                         \
    "1: the controller's machine estimates are the plant's (Rc ignored); 0: use drive.est_* as given")    \
  X(computation_delay_ticks, "delay", "-", 1.0, 0.0, 1.0, true, true, true,                               \
    "Current-loop periods between sampling and applying the voltage (1: the usual one-sample delay)")     \
  X(measurement_delay_ticks, "meas. delay", "-", 0.0, 0.0, 16.0, true, true, true,                        \
    "Position-controller periods by which the measured position and speed lag the shaft")

struct SimParams {
  SMC_SIM_PARAMS(SMC_DECLARE_FIELD)
};
std::span<const FieldSpec<SimParams>> sim_param_table();

inline PlantIntegration plant_integration(const SimParams& p) {
  return control::param_enum(p.integration, PlantIntegration::exact);
}

struct Scenario {
  std::string name = "paper";
  std::string description;
  PlantParams plant;
  InverterParams inverter;
  SensorParams sensors;
  LoadParams load = load_preset(LoadCondition::nominal);
  std::optional<LoadProfile> load_profile;  ///< condition = user profile
  control::DriveParams drive;
  control::ControllerKind controller = control::ControllerKind::hosm;
  control::ControllerGains gains;
  control::ReferenceParams reference;
  std::optional<OwnedReferenceTable> reference_table;  ///< reference kind = table
  SimParams sim;
  /// An identification test in place of the reference and the position controller (ident.test =
  /// none: a normal run). Written to a file only when a test is chosen.
  control::IdentParams ident;
  /// A frequency-response excitation added to i*_qse (excite.signal = off: none). Written to a file
  /// only when one is chosen.
  control::ExciteParams excite;
};

/// The paper scenario (spec section 6) with the given controller and load condition.
Scenario paper_scenario(control::ControllerKind c = control::ControllerKind::hosm,
                        LoadCondition condition = LoadCondition::nominal);

/// Fewest output samples a run may produce (sim.duration_s x the output rate f_current_Hz /
/// position_divider / output_divider): metrics over fewer cannot judge it (one sample at
/// output_divider = 1e6 hid a lost-tracking run), and a 1e-9 s run "completed" with none.
inline constexpr double kMinRunSamples = 100.0;
/// Most output samples a run may produce: the paper's 5 kHz for 600 s (sim.duration_s's maximum).
/// What one run can make a program hold is bounded by it (the workbench keeps every sample; smc-sim
/// writes about 300 bytes of CSV per sample, 0.9 GB for the longest run).
inline constexpr double kMaxRunSamples = 3e6;

/// Output samples per second of simulated time: f_current_Hz / position_divider / output_divider.
double output_rate_Hz(const Scenario& s);

/// Every problem of the scenario, one message each (empty: valid).
std::vector<std::string> validate_scenario(const Scenario& s);

/// The drive parameters the controller actually uses (estimates copied from the plant when asked).
control::DriveParams effective_drive(const Scenario& s);

/// Simulation start: the DC load ramps in before t = 0, so a run starts at its ramp start.
double start_time_s(const Scenario& s);

}  // namespace smc::model
