#pragma once
// Scenario documents: versioned JSON (format "smc-workbench-scenario", version 2).
//
//   { "format": "smc-workbench-scenario", "version": 2, "name": "...", "description": "...",
//     "controller": "hosm", "plant": {...}, "inverter": {...}, "sensors": {...}, "load": {...},
//     "drive": {...}, "gains": {...}, "reference": {...}, "sim": {...},
//     "load_profile": [[t_s, T_N_m], ...], "reference_table": [[t_s, theta_rad(, omega, alpha)], ...] }
//
// Each group holds parameter keys of its table (units in the key); missing keys keep their default,
// so a preset lists only what differs. An unknown key, a wrong type or an out-of-range value is an
// error naming the key ("gains.hosm_W"). Infinity is written "inf". Version 1 documents (keys by the
// paper's symbols, e.g. "Rs", and "condition" at the top level) are migrated on load.
// `load.condition` and `reference.ref_kind` also accept their names ("dcload", "cos1").
#include <cstddef>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "model/scenario.h"

namespace smc::model {

inline constexpr int kScenarioFormatVersion = 2;

// What a scenario file can make a program hold: its size is checked before it is read (a reference
// table of 10^5 rows is about 8 MB), and its strings before they are kept (a 10 MB name hung the
// workbench's run list and plot legends).
inline constexpr std::uintmax_t kMaxScenarioFileBytes = 64u << 20;
inline constexpr std::size_t kMaxNameChars = 200;           ///< `name` (becomes a run's name)
inline constexpr std::size_t kMaxDescriptionChars = 10000;  ///< `description`

std::variant<Scenario, std::string> scenario_from_json(std::string_view text);
std::string scenario_to_json(const Scenario& s);
/// The same document as a JSON value, for files that embed scenarios (sessions); a value read from a
/// file must have passed model/json_check.h's checks first.
std::variant<Scenario, std::string> scenario_from_json_value(const nlohmann::json& doc);
nlohmann::json scenario_to_json_value(const Scenario& s);

std::variant<Scenario, std::string> load_scenario_file(const std::string& path);

/// Applies "group.key=value" (or a key unique across groups, or controller=NAME); an error names why.
std::optional<std::string> apply_scenario_override(Scenario& s, std::string_view assignment);

/// A table row's value from JSON: a number, "inf"/"-inf", or (an enumeration row) one of its names;
/// otherwise an error that names `where` ("gains.hosm_W") and what is allowed. Not range-checked.
std::variant<double, std::string> param_value_from_json(const control::ParamSpec& spec,
                                                        const nlohmann::json& value,
                                                        const std::string& where);

/// Condition names: "nominal", "inertia", "dcload", "profile".
const char* load_condition_name(LoadCondition c);
std::optional<LoadCondition> parse_load_condition(std::string_view name);

}  // namespace smc::model
