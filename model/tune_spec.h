#pragma once
// Tuning specs: versioned JSON (format "smc-workbench-tune", version 1) that says which gains of a
// scenario's controller to tune, within which bounds, against which cost, and how (model/tune.h):
//
//   { "format": "smc-workbench-tune", "version": 1, "name": "...", "description": "...",
//     "scenario": "paper" | "FILE.json" (relative to the spec's folder) | { a scenario document },
//     "set": ["sim.duration_s=1", ...],            overrides, as smc-sim run --set
//     "controller": "hosm",                         default: the scenario's
//     "gains": [ {"key": "hosm_W", "min": 1, "max": 100, "scale": "log", "start": 8}, ... ],
//     "cost": { "terms": [ {"metric": "theta_err_rms_rad", "weight": 100}, ... ],
//               "current_cap_A": 6, "cap_penalty_per_A": 10, "failure_cost": 100 },
//     "robust": { "draws": 16, "aggregate": "mean_k_sigma", "k": 1, "held_out": 200,
//                 "axes": [ {"key": "plant.J_kg_m2", "kind": "uniform", "min": 0.8, "max": 2.2,
//                            "relative": true}, ... ],     random axes of a sweep spec (model/sweep_spec.h)
//                 "estimates": "nominal" },                  (default; or "follow_plant")
//     "optimizer": { "max_evaluations": 3000, "population": 0, "sigma0": 0.3, "tol_x": 1e-3,
//                    "tol_fun": 1e-6, "polish_evaluations": 0, "polish_xtol": 1e-4 },
//     "seed": 1 }
//
// Robust tuning: the candidates run on M plant draws of the "axes" (random kinds only; as in a sweep
// spec over the base scenario, with the same seed; the drive keeps the nominal estimates), draws 0 ..
// M-1 for every candidate (common random numbers); the held-out check uses draws M .. M+H-1, which the
// tuning never saw. An "lhs" axis stratifies M draws and has no held-out ones.
// Gain keys are the controller registry's (control/controller_params.h); bounds must lie in the
// gain's own range; "start" defaults to the scenario's value (clipped into the bounds). The scalar
// options of cost, robust and optimizer are the parameter tables below (one definition: reading,
// the schema of `smc-sim schema --tune`, defaults). Metric names are model/metrics.h's kMetricFields.
// Every error names its key ("gains[2].max", "cost.terms[0].metric") and what is allowed.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "model/param_table.h"
#include "model/plant_params.h"  // SMC_DECLARE_FIELD
#include "model/scenario.h"
#include "model/sweep_spec.h"

namespace smc::model {

inline constexpr int kTuneFormatVersion = 1;

// X(field, symbol, unit, default, min, max, min_inclusive, max_inclusive, integer, help)
#define SMC_TUNE_COST_PARAMS(X)                                                                      \
  X(current_cap_A, "i_cap", "A", kInf, 0.0, kInf, false, true, false,                                \
    "Cap on max |i*_qse|: each ampere above it adds cap_penalty_per_A to a run's cost; inf: no cap") \
  X(cap_penalty_per_A, "w_cap", "1/A", 10.0, 0.0, 1e9, true, true, false,                            \
    "Cost per ampere of max |i*_qse| above current_cap_A")                                           \
  X(failure_cost, "c_fail", "-", 100.0, 0.0, 1e12, false, true, false,                               \
    "A run that loses tracking costs its terms + c_fail; one that diverges 2 to 3 c_fail (earlier: more)")

enum class RobustAggregate { mean_k_sigma = 0, worst = 1 };
inline constexpr const char* kRobustAggregateNameList[] = {"mean_k_sigma", "worst"};
inline constexpr control::ParamNames kRobustAggregateNames{kRobustAggregateNameList, 2};

#define SMC_TUNE_ROBUST_PARAMS(X)                                                                          \
  X(draws, "M", "-", 0.0, 0.0, 1000.0, true, true, true,                                                   \
    "Monte Carlo plant draws each candidate is run on (common random numbers); 0: the nominal plant only") \
  X(aggregate, "aggregate", "-", 0.0, 0.0, 1.0, true, true, kRobustAggregateNames,                         \
    "Cost over the draws: mean_k_sigma (mean + k * standard deviation) or worst (the largest)")            \
  X(k, "k", "-", 1.0, 0.0, 100.0, true, true, false, "The k of mean + k * sigma")                          \
  X(held_out, "M_check", "-", 0.0, 0.0, 10000.0, true, true, true,                                         \
    "Draws held out from the tuning, on which the tuned and the start gains are checked at the end")

#define SMC_TUNE_OPTIMIZER_PARAMS(X)                                                                       \
  X(max_evaluations, "evals", "-", 3000.0, 1.0, 1e6, true, true, true,                                     \
    "CMA-ES budget of cost evaluations (a generation that would exceed it is not started)")                \
  X(population, "lambda", "-", 0.0, 0.0, 1000.0, true, true, true,                                         \
    "CMA-ES candidates per generation, evaluated in parallel; 0: 4 + floor(3 ln n) for n gains")           \
  X(sigma0, "sigma0", "-", 0.3, 0.0, 1.0, false, true, false,                                              \
    "Initial CMA-ES step size, in box units (each gain's bounds map onto [0, 1], log or linear)")          \
  X(tol_x, "tol_x", "-", 1e-3, 0.0, 1.0, false, true, false,                                               \
    "Converged when the CMA-ES step size (times the largest standard deviation) is below this, box units") \
  X(tol_fun, "tol_fun", "-", 1e-6, 0.0, 1.0, true, true, false,                                            \
    "Converged when the recent best costs lie within tol_fun * (1 + |best|)")                              \
  X(polish_evaluations, "polish", "-", 0.0, 0.0, 1e5, true, true, true,                                    \
    "Budget of the BOBYQA polish (nlopt) from the CMA-ES best; 0: no polish")                              \
  X(polish_xtol, "polish_xtol", "-", 1e-4, 0.0, 1.0, false, true, false,                                   \
    "BOBYQA stops when a step changes every box coordinate by less than this")

struct TuneCostParams {
  SMC_TUNE_COST_PARAMS(SMC_DECLARE_FIELD)
};
struct TuneRobustParams {
  SMC_TUNE_ROBUST_PARAMS(SMC_DECLARE_FIELD)
};
struct TuneOptimizerParams {
  SMC_TUNE_OPTIMIZER_PARAMS(SMC_DECLARE_FIELD)
};
std::span<const FieldSpec<TuneCostParams>> tune_cost_param_table();
std::span<const FieldSpec<TuneRobustParams>> tune_robust_param_table();
std::span<const FieldSpec<TuneOptimizerParams>> tune_optimizer_param_table();

inline RobustAggregate robust_aggregate(const TuneRobustParams& r) {
  return control::param_enum(r.aggregate, RobustAggregate::mean_k_sigma);
}

/// One tuned gain: a row of control::controller_gain_table() and its bounds.
struct TuneGain {
  std::size_t row = 0;  ///< index into controller_gain_table()
  double min = 0, max = 0;
  bool log = false;  ///< log scaling: the box coordinate is log(g / min) / log(max / min)
  double start = 0;
  const char* key() const;
};

/// weight * the metric kMetricFields[metric] of a run.
struct CostTerm {
  std::size_t metric = 0;
  double weight = 0;
};

struct TuneSpec {
  std::string name, description;
  std::string scenario_source;  ///< "paper", the file as given, or "inline"
  std::vector<std::string> sets;
  Scenario base;  ///< the scenario with the overrides and the controller applied (validated)
  std::vector<TuneGain> gains;
  std::vector<CostTerm> terms;
  TuneCostParams cost;
  TuneRobustParams robust;
  TuneOptimizerParams optimizer;
  std::uint64_t seed = 1;
  /// Robust tuning and the held-out check: the random axes as a sweep spec over `base` (its base has the
  /// estimates frozen at the nominal plant), draws = robust.draws (+ held_out); empty without "axes".
  std::optional<SweepSpec> uncertainty;
  std::string document;  ///< the spec as read (JSON text), for the result file
};

/// base_dir: where a "scenario" file name is looked up (the spec file's folder).
std::variant<TuneSpec, std::string> tune_spec_from_json(std::string_view text, const std::string& base_dir);
std::variant<TuneSpec, std::string> load_tune_spec_file(const std::string& path);

/// A gain's value at box coordinate u in [0, 1], and back.
double gain_at(const TuneGain& g, double u);
double gain_coordinate(const TuneGain& g, double value);

/// The JSON Schema (draft 2020-12) of tuning specs, from the tables (`smc-sim schema --tune`).
std::string tune_spec_json_schema();

}  // namespace smc::model
