#pragma once
// Scenario parameters addressed by "group.key" ("gains.hosm_W", "plant.J_kg_m2"), read and written
// straight through the parameter tables (plant_param_table(), control::controller_gain_table(), ...):
// the programmatic form of `--set group.key=value` for code that sets many values per second (sweeps,
// tuning), without the JSON round trip of apply_scenario_override().
//
// Inputs: a path "group.key" (groups: plant, inverter, sensors, load, drive, gains, reference, sim; the
// key is a table key, or its paper symbol). Outputs: a ScenarioKey (group and table row) or a message
// naming what is allowed; get()/set() of that parameter on a Scenario, set() range-checked.
// `load.condition` is special as on the command line: setting it brings the condition's preset
// (load_preset), so apply it before other load keys.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "control/param_spec.h"
#include "model/scenario.h"

namespace smc::model {

enum class ScenarioGroup { plant, inverter, sensors, load, drive, gains, reference, sim };
inline constexpr const char* kScenarioGroupNames[] = {"plant", "inverter", "sensors",   "load",
                                                      "drive", "gains",    "reference", "sim"};
inline constexpr std::size_t kScenarioGroupCount = 8;

struct ScenarioKey {
  ScenarioGroup group = ScenarioGroup::plant;
  std::size_t row = 0;                       ///< index in the group's table
  const control::ParamSpec* spec = nullptr;  ///< the row's spec (key, range, names)

  /// "gains.hosm_W"
  std::string path() const;
  bool is_load_condition() const {
    return group == ScenarioGroup::load && std::string_view(spec->key) == "condition";
  }
};

/// Resolves "group.key"; the error names the path and lists the groups, or the group's keys.
std::variant<ScenarioKey, std::string> resolve_scenario_key(std::string_view path);

/// Every parameter, group by group in kScenarioGroupNames' order, each table's rows in order (what a
/// user may pick as a sweep axis).
std::vector<ScenarioKey> all_scenario_keys();

/// The parameter's value in `s` (as a double).
double get_scenario_value(const Scenario& s, const ScenarioKey& key);

/// Sets the parameter when `value` is in its range (load.condition: its preset); otherwise returns
/// "group.key (symbol) = v is above the allowed range ..." and leaves `s` unchanged.
std::optional<std::string> set_scenario_value(Scenario& s, const ScenarioKey& key, double value);

}  // namespace smc::model
