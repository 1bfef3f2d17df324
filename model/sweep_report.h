#pragma once
// The Monte Carlo robustness report of a finished sweep (`smc-sim robust`): per controller, the
// distribution of each run metric over its points, the fraction tracked, and the worst point.
//
// Input: a sweep folder (sweep.json, results.csv, base.json; model/sweep.h). Output: RobustReport, as
// Markdown (robust.md) and CSV (robust.csv, one row per controller).
//   distribution   over the points that ran to the end (tracked and untracked): median, p95 and worst.
//                  "p95" is the value 95 % of those points do at least as well as and "worst" the worst
//                  value, where worse is larger for every metric but time_in_boundary_s (smaller).
//   tracked        fraction of the controller's points whose status is tracked (all points count,
//                  diverged and invalid ones too).
//   worst point    the most severe status (diverged or tripped, then untracked, then tracked), and
//                  within it the largest max |theta_err|; invalid points are never the worst (no run).
#include <cstddef>
#include <string>
#include <variant>
#include <vector>

#include "model/sweep.h"

namespace smc::model {

struct MetricDistribution {
  std::size_t n = 0;  ///< points it is taken over
  double median = 0, p95 = 0, worst = 0;
};

struct ControllerRobustness {
  control::ControllerKind controller = control::ControllerKind::hosm;
  std::size_t points = 0;
  std::size_t counts[5] = {};  ///< by PointStatus
  double tracked_fraction = 0;
  std::vector<MetricDistribution> metrics;  ///< one per kMetricFields entry
  bool has_worst = false;
  std::size_t worst_index = 0;
  std::string worst_status, worst_cause;
  std::vector<std::string> worst_values;  ///< the worst point's axis values, as in results.csv
  double worst_theta_err_max_rad = 0;
};

struct RobustReport {
  std::size_t rows = 0;                           ///< rows of results.csv read
  bool complete = true;                           ///< every point of the sweep has a row
  std::vector<ControllerRobustness> controllers;  ///< in the spec's order
};

/// Reads `dir`'s results.csv (the spec gives its columns); an error names the file and line.
std::variant<RobustReport, std::string> robust_report(const SweepSpec& spec, const std::string& dir);

/// robust.md: the summary, per-controller tables and each worst point with its reproducing command
/// (the commands name `dir`'s base.json).
std::string robust_markdown(const SweepSpec& spec, const RobustReport& r, const std::string& dir);
/// robust.csv: controller, points, the counts, tracked_fraction, worst_index, then per metric KEY_median,
/// KEY_p95, KEY_worst.
std::string robust_csv(const RobustReport& r);

}  // namespace smc::model
