#pragma once
// Load conditions of the paper's section 6 (spec section 6) and a user torque profile.
//
// Input: LoadParams, an optional LoadProfile and the time t [s]. Output: the load torque [N m];
//   positive opposes positive rotation: J dw/dt = Te - T_fric - T_load (eq. 2).
//   nominal, high inertia:  T_load = 0 (the flywheel enters through J_added_kg_m2, J = 0.06 + J_added);
//   DC-motor load:          T_load = T0 ramp(t) (1 + r sin(2 pi f_r t)),
//                           ramp = clamp((t - t_start)/t_ramp, 0, 1)  (t_ramp = 0: a step at t_start);
//   user profile:           T_load = linear interpolation of (t_k, T_k), held beyond the ends.
// load_preset() gives each condition's paper values; --set overrides are applied on top of it.
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "model/param_table.h"
#include "model/plant_params.h"  // SMC_DECLARE_FIELD, shared by every parameter table

namespace smc::model {

inline constexpr double kRatedTorque_N_m = 14.96;  ///< 3 hp at 1430 rpm (spec section 4)

enum class LoadCondition { nominal = 0, high_inertia = 1, dc_load = 2, user_profile = 3 };
/// The conditions' names in files and on the command line, indexed by the enum.
inline constexpr const char* kLoadConditionNameList[] = {"nominal", "inertia", "dcload", "profile"};
inline constexpr control::ParamNames kLoadConditionNames{kLoadConditionNameList, 4};

// X(field, symbol, unit, default, min, max, min_inclusive, max_inclusive, integer, help)
#define SMC_LOAD_PARAMS(X)                                                                     \
  X(condition, "condition", "-", 0.0, 0.0, 3.0, true, true, kLoadConditionNames,               \
    "0: nominal, 1: high inertia, 2: DC-motor load, 3: user torque profile (paper section 6)") \
  X(J_added_kg_m2, "J_added", "kg m^2", 0.0, 0.0, 100.0, true, true, false,                    \
    "Inertia coupled to the shaft; the high-inertia preset adds 0.06 so J doubles to 0.12")    \
  X(T0_N_m, "T0", "N m", 3.74, -100.0, 100.0, true, true, false,                               \
    "DC-load torque; 25 % of rated (judgement 12); full load 14.96 N m exceeds the 9 A gains") \
  X(ripple_ratio, "r", "-", 0.1, 0.0, 1.0, true, true, false, "DC-load ripple amplitude / T0") \
  X(ripple_Hz, "f_r", "Hz", 100.0, 0.0, 1e5, true, true, false, "DC-load ripple frequency")    \
  X(ramp_start_s, "t_ramp0", "s", -0.5, -100.0, 100.0, true, true, false,                      \
    "DC load starts ramping in here, before the reference leaves zero at t = 0")               \
  X(ramp_duration_s, "t_ramp", "s", 0.2, 0.0, 100.0, true, true, false,                        \
    "Duration of the linear DC-load ramp; 0 applies T0 as a step")

struct LoadParams {
  SMC_LOAD_PARAMS(SMC_DECLARE_FIELD)
};

/// The load table, in declaration order.
std::span<const FieldSpec<LoadParams>> load_param_table();

inline LoadCondition load_condition(const LoadParams& p) {
  return control::param_enum(p.condition, LoadCondition::nominal);
}

/// The paper's values for each condition (other fields at their table defaults).
LoadParams load_preset(LoadCondition c);

/// The paper's literal "full-load" DC load, T0 = 14.96 N m (selectable; expected to exceed the gains).
LoadParams full_rated_dc_load();

struct LoadPoint {
  double t_s;
  double T_N_m;
};

/// Piecewise-linear torque over time; times strictly increasing, at least one point.
struct LoadProfile {
  std::vector<LoadPoint> points;

  /// Linear interpolation, held constant before the first and after the last point.
  double torque_at(double t_s) const;
};

// Bounds of a profile's values: the torque as load.T0_N_m's range, times as a reference table's.
inline constexpr double kProfileMaxAbsTime_s = 1e4;
inline constexpr double kProfileMaxAbsTorque_N_m = 100.0;

/// Parses CSV text: two columns, time [s] and torque [N m]; an optional header line (a first line
/// without numbers); '#' starts a comment; blank lines are skipped. Values must lie within the bounds
/// above. Errors name the line number.
std::variant<LoadProfile, std::string> parse_load_profile_csv(std::string_view text);

/// Reads and parses a CSV file; errors name the file.
std::variant<LoadProfile, std::string> read_load_profile_file(const std::string& path);

/// Range checks plus: condition 3 needs a profile.
std::vector<std::string> validate_load(const LoadParams& p, const LoadProfile* profile);

/// 0 before the ramp, 1 after it.
double load_ramp(const LoadParams& p, double t_s);

/// Load torque at t_s [N m]. A user-profile condition without a profile gives 0 (validate_load
/// reports it).
double load_torque_N_m(const LoadParams& p, const LoadProfile* profile, double t_s);
/// false: load_torque_N_m() is 0 at every t (nominal and high inertia: no active torque).
inline bool load_has_torque(const LoadParams& p) {
  const int c = static_cast<int>(p.condition);
  return c == static_cast<int>(LoadCondition::dc_load) || c == static_cast<int>(LoadCondition::user_profile);
}

}  // namespace smc::model
