#pragma once
// Sweep specifications: versioned JSON (format "smc-workbench-sweep", version 1) describing a set of
// closed-loop runs - a base scenario, the controllers, and axes over scenario parameters.
//
//   { "format": "smc-workbench-sweep", "version": 1, "name": "...", "description": "...",
//     "base": "../scenarios/paper.json" | "paper" | { scenario document },
//     "controllers": ["hosm", "sgn"],                       (default: the base's controller)
//     "axes": [ { "key": "gains.hosm_rho", "kind": "linear", "from": 0.1, "to": 1, "count": 10 },
//               { "key": "plant.J_kg_m2", "kind": "normal", "mean": 1, "sd": 0.1, "relative": true } ],
//     "points": 1000, "seed": 1,                            (random draws per grid point; the seed)
//     "estimates": "nominal" | "follow_plant" }             (default "nominal", see below)
//
// Axes (`key`: any scenario parameter "group.key", model/scenario_keys.h; each key at most once):
//   grid kinds, whose values are known: "values" ("values": [numbers, or names of an enumeration
//   row]), "linear" and "log" ("from", "to", "count"; log needs from, to > 0; the ends are exact, the values
//   between rounded to 15 significant digits, so that 0.1 .. 1 in 10 steps gives 0.9, not
//   0.8999999999999999); random kinds, drawn per point: "uniform", "log_uniform", "lhs" (Latin hypercube)
//   ("min", "max"), "normal" ("mean", "sd") and "truncated_normal" ("mean", "sd", "min", "max"). "relative":
//   true makes every number of the axis a factor of the base scenario's value.
// Points: the Cartesian product of the grid axes x `points` random draws (1 when no axis is random) x
// every controller, in that order (the last grid axis varies fastest among the grid axes, the
// controller fastest of all, so the controllers of one plant are neighbours and share its tables):
//   k = (grid_index * draws + m) * controllers + controller.
// Draw m of random axis a is a pure function of (seed, m, a) - a counter-based generator (SplitMix64
// finaliser), no generator state - so a point does not depend on which points ran before it (jobs,
// shards and resumes give the same bytes), and draw m is the same plant for every controller and grid
// point (common random numbers). LHS: stratum of draw m on axis a is a keyed pseudo-random permutation
// of 0 .. points-1 (a Feistel network), so each of the `points` strata [j/points, (j+1)/points) of
// [min, max] holds exactly one draw.
// Estimates: uncertainty perturbs the plant, not what the drive believes. With "nominal" (the default)
// and any plant.* axis, the base's effective estimates (control::DriveParams est_*, resolved by
// effective_drive()) are frozen into drive.est_* and sim.estimates_follow_plant is set to 0, so every
// draw keeps the nominal estimates and detunes the field orientation; "follow_plant" leaves the base
// as it is (with the default sim.estimates_follow_plant = 1 the estimates follow each draw).
//
// Errors name the key ("axes[2].count", "controllers[1]") and what is allowed. Values of grid axes and
// the bounds of random axes are checked against the parameter's range when the spec is read; a draw
// outside it (a normal axis), or a point whose scenario is invalid, becomes a row with its cause.
#include <cstddef>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "control/controller_params.h"
#include "model/scenario.h"
#include "model/scenario_keys.h"

namespace smc::model {

inline constexpr int kSweepFormatVersion = 1;
inline constexpr const char* kSweepFormat = "smc-workbench-sweep";
/// Limits against specs that would run for ever or exhaust memory while being read.
inline constexpr std::size_t kMaxSweepPoints = 1'000'000'000;
inline constexpr std::size_t kMaxAxisValues = 1'000'000;
inline constexpr std::size_t kMaxSweepAxes = 32;

enum class AxisKind { values, linear, log, uniform, log_uniform, lhs, normal, truncated_normal };
inline constexpr const char* kAxisKindNames[] = {"values",      "linear", "log",    "uniform",
                                                 "log_uniform", "lhs",    "normal", "truncated_normal"};

struct SweepAxis {
  ScenarioKey key;
  AxisKind kind = AxisKind::values;
  bool relative = false;
  double base_value = 0.0;  ///< the parameter's value in the base scenario (factor of relative axes)
  /// Grid kinds: every value, already scaled (relative) - what the points take, in order.
  std::vector<double> values;
  std::vector<double> given;  ///< "values" axes: the numbers as given (unscaled; names as their index)
  // The kind's numbers as given (unscaled): linear/log from, to, count; uniform/log_uniform/lhs/
  // truncated_normal min, max; normal/truncated_normal mean, sd.
  double from = 0, to = 0, min = 0, max = 0, mean = 0, sd = 0;
  std::size_t count = 0;

  bool is_grid() const {
    return kind == AxisKind::values || kind == AxisKind::linear || kind == AxisKind::log;
  }
};

struct SweepSpec {
  std::string name;  ///< from the spec, else the file name without .json, else "sweep"
  std::string description;
  Scenario base_as_given;  ///< the base scenario as read (what the spec's hash covers)
  Scenario base;           ///< the base every point starts from (estimates frozen, see above)
  std::vector<control::ControllerKind> controllers;
  std::vector<SweepAxis> axes;  ///< in the spec's order (the order of results.csv's columns)
  std::size_t draws = 1;        ///< `points`: random draws per grid point (1 without random axes)
  std::uint64_t seed = 1;
  bool estimates_nominal = true;
  bool estimates_frozen = false;  ///< the base's estimates were frozen (nominal and a plant axis)

  std::size_t grid_size() const;    ///< product of the grid axes' value counts (1 without)
  std::size_t point_count() const;  ///< controllers x grid_size x draws
  bool has_random_axes() const;
};

/// Reads a spec; relative `base` paths are taken from `base_dir` (the spec file's folder).
/// `default_name`: the name when the spec has none.
std::variant<SweepSpec, std::string> sweep_spec_from_json(std::string_view text, const std::string& base_dir,
                                                          const std::string& default_name = "sweep");
std::variant<SweepSpec, std::string> sweep_spec_from_json_value(const nlohmann::json& doc,
                                                                const std::string& base_dir,
                                                                const std::string& default_name = "sweep");
std::variant<SweepSpec, std::string> load_sweep_spec_file(const std::string& path);

/// The spec with its base scenario inline and every field explicit: reading it again gives the same
/// spec (and the same canonical form). What sweep.json stores and the hash covers.
nlohmann::json sweep_spec_canonical(const SweepSpec& spec);
/// FNV-1a 64 of the compact dump of sweep_spec_canonical(), as 16 hex digits.
std::string sweep_spec_hash(const SweepSpec& spec);

/// The JSON Schema (draft 2020-12) of sweep specs (`smc-sim schema --sweep`).
std::string sweep_json_schema();

}  // namespace smc::model
