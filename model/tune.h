#pragma once
// Automatic gain tuning (issue 12, section 3): CMA-ES (model/cmaes.h) over the spec's gains in box
// coordinates, then an optional BOBYQA polish (nlopt), minimising the spec's cost (model/tune_spec.h).
//
// The cost of one run (RunReport, model/runner.h):
//   tracked:        sum_i weight_i * metric_i + cap_penalty_per_A * max(0, max |i*_qse| - current_cap_A)
//   tracking lost:  the same + failure_cost      (tracking_verdict(), model/metrics.h)
//   no completion:  failure_cost * (3 - t_reached / T_run), in [2, 3] failure_cost (earlier: more)
// CMA-ES may restart (IPOP: twice the population, from a random point) after converging, within the
// one evaluation budget; the polish starts from the best of all runs.
// A candidate's cost is that of its run on the scenario's plant, or - robust tuning - the mean + k sigma
// (or the worst) of its runs on M plant draws, the same draws for every candidate (common random
// numbers). Candidates of a generation, and the draws of a candidate, run in parallel on a WorkerPool;
// every result goes to its own slot, so the result does not depend on the number of jobs. The same spec
// and seed give the same result.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "model/cmaes.h"
#include "model/runner.h"
#include "model/tune_spec.h"

namespace smc::model {

class WorkerPool;

/// The spec's base scenario with its tuned gains set to `gains` (one value per spec.gains entry).
Scenario scenario_with_gains(const TuneSpec& spec, const std::vector<double>& gains);

/// The cost of one finished run under the spec's cost (above).
double run_cost(const TuneSpec& spec, const Scenario& s, const RunReport& r);

/// The gains at box point u, and the box point of gains.
std::vector<double> gains_at(const TuneSpec& spec, const std::vector<double>& u);
std::vector<double> gains_coordinates(const TuneSpec& spec, const std::vector<double>& gains);

/// Evaluates candidates (gain vectors) in parallel: each candidate's runs on the plants of the spec.
class TuneEvaluator {
 public:
  TuneEvaluator(const TuneSpec& spec, WorkerPool& pool);
  /// The cost of each candidate, in order.
  std::vector<double> costs(const std::vector<std::vector<double>>& gains);
  /// Runs done so far.
  long runs() const { return runs_; }
  /// The robust aggregate (mean + k sigma, or the worst) of one candidate's per-plant costs.
  static double aggregate(const TuneSpec& spec, const double* costs, std::size_t n);

 private:
  const TuneSpec& spec_;
  WorkerPool& pool_;
  std::vector<Scenario> plants_;  // the scenario once per plant (the nominal one, or each draw)
  long runs_ = 0;
};

struct TuneHistoryRow {
  long evaluation = 0;     ///< 0: the start point; then 1, 2, ...
  const char* phase = "";  ///< "start", "cma-es", "polish"
  double cost = 0;
  std::vector<double> gains;
};

struct TuneGeneration {
  long evaluations = 0;  ///< after this generation
  double best_cost = 0;  ///< best so far
  double sigma = 0;
};

/// A gain set on the held-out draws (robust.held_out of them, never seen by the tuning).
struct HeldOutCheck {
  std::size_t draws = 0;  ///< 0: no check
  double cost = 0;        ///< aggregated as the robust cost (mean + k sigma, or the worst)
  double mean_cost = 0, worst_cost = 0;
  std::size_t worst_draw = 0;  ///< its draw index m (a sweep of the same axes and seed reproduces it)
  double tracked_fraction = 0;
  std::vector<double> metric_median, metric_worst;  ///< per kMetricFields entry (worst: the largest)
};

/// One gain set judged at the end: its cost, its run on the scenario's own (nominal) plant, and the
/// held-out draws.
struct TuneCheck {
  std::vector<double> gains;
  double cost = 0;
  RunReport nominal;
  HeldOutCheck held_out;
};

struct TuneResult {
  std::vector<double> start_gains, best_gains;
  double start_cost = 0, best_cost = 0;
  std::vector<TuneHistoryRow> history;  ///< every evaluation, in order
  std::vector<TuneGeneration> generations;
  long cma_evaluations = 0, polish_evaluations = 0, runs = 0;
  CmaesStop stop = CmaesStop::none;  ///< why the first CMA-ES run stopped
  long evaluations_to_stop = 0;      ///< evaluations of the first CMA-ES run (to convergence, or the budget)
  long restarts = 0;                 ///< IPOP restarts done after it
  long best_evaluation = 0;          ///< the evaluation that found best_cost
  double cma_best_cost = 0;          ///< before the polish
  std::string polish_note;           ///< what the polish did (or why it did not run)
  bool cancelled = false;
  double wall_s = 0;
  TuneCheck reference;  ///< the base scenario's own gains (the paper's, for the paper scenario)
  TuneCheck tuned;      ///< best_gains
};

struct TuneProgress {
  const char* phase;
  long evaluations;
  double best_cost;
  double sigma;                           ///< CMA-ES step size (box units); NaN in the polish
  const std::vector<double>* best_gains;  ///< the best gains so far (valid during the call)
};

/// `gains` on the spec's held-out draws (an empty check without them).
HeldOutCheck check_held_out(const TuneSpec& spec, WorkerPool& pool, const std::vector<double>& gains);

/// Runs the tuning. `progress` (may be empty) is called after each generation and polish step, on the
/// calling thread; `stop` (may be null) ends it after the current generation (result.cancelled).
TuneResult run_tuning(const TuneSpec& spec, WorkerPool& pool,
                      const std::function<void(const TuneProgress&)>& progress = {},
                      const std::atomic<bool>* stop = nullptr);

/// DIR/tune.json's text: the spec, the result, counts and wall time.
std::string tune_result_json(const TuneSpec& spec, const TuneResult& r, const char* project_version);
/// DIR/history.csv's text: evaluation,phase,cost,<gain keys...>, one row per evaluation.
std::string tune_history_csv(const TuneSpec& spec, const TuneResult& r);

}  // namespace smc::model
