#pragma once
// Sweeps: a spec (model/sweep_spec.h) expanded into points and run on worker threads with the
// metrics-only path (ClosedLoop::run(MetricsSink&)); one CSV row per point, in point order.
//
// The API for other callers (tuning, the workbench):
//   sweep_point(spec, k)           point k: its controller, grid index, draw index and axis values
//   point_scenario(spec, k)        the scenario of point k (or why it is invalid)
//   apply_random_draw(spec, m, s)  draw m of the spec's random axes applied to any scenario s: the same
//                                  plant for every candidate (common random numbers); held-out draws
//                                  are simply other m (m >= spec.draws; not with an LHS axis)
//   draw_scenarios(spec, s, m0, M) M scenarios: s under draws m0 .. m0+M-1
//   run_point(spec, k)             one point's run (metrics, outcome, verdict)
//   run_points(...)                many points on N threads, results handed over in point order
//   run_sweep(spec, options)       the files: DIR/results.csv, DIR/sweep.json, DIR/base.json
//
// results.csv (io/csv.h; numbers as the shortest text that reads back to the same double, so rows are
// byte-identical across --jobs, --shard and --resume), one header line and one line per point:
//   index, controller, one column per axis (its "group.key"; enumeration values by name), status
//   (tracked | untracked | diverged | tripped | invalid), t_end_s, samples, the metrics of
//   model/metrics.h (kMetricFields, empty for an invalid point), cause (the verdict, the divergence or
//   the invalid value; empty when tracked).
// sweep.json: the canonical spec, its hash, the shard, counts, status (running | interrupted |
// complete), wall time and rate (wall-clock figures only here, never in results.csv).
// base.json: the scenario every point starts from; each point's reproducing command is
//   smc-sim run DIR/base.json --controller NAME --set group.key=value ... --out DIR/point-K
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "model/runner.h"
#include "model/sweep_spec.h"

namespace smc::model {

struct SweepPoint {
  std::size_t index = 0;
  control::ControllerKind controller = control::ControllerKind::hosm;
  std::size_t grid_index = 0;
  std::size_t draw = 0;        ///< m, the random draw (0 without random axes)
  std::vector<double> values;  ///< one per axis, in the spec's order
};

/// Point k (< spec.point_count()).
SweepPoint sweep_point(const SweepSpec& spec, std::size_t k);

/// The value of random axis `axis` (an index into spec.axes; not a grid axis) in draw m.
double random_axis_value(const SweepSpec& spec, std::size_t axis, std::size_t m);

/// The point's scenario: spec.base, its controller, its axis values (load.condition first), validated.
/// An error says which value or which check failed.
std::variant<Scenario, std::string> point_scenario(const SweepSpec& spec, const SweepPoint& p);
std::variant<Scenario, std::string> point_scenario(const SweepSpec& spec, std::size_t k);

/// Sets the random axes' values of draw m on `s` (the grid axes are left alone); an error names the
/// value out of range. Draws with an LHS axis exist only for m < spec.draws.
std::optional<std::string> apply_random_draw(const SweepSpec& spec, std::size_t m, Scenario& s);
/// `s` under draws first .. first+count-1 (each validated: an error names the draw).
std::variant<std::vector<Scenario>, std::string> draw_scenarios(const SweepSpec& spec, const Scenario& s,
                                                                std::size_t first, std::size_t count);

enum class PointStatus { tracked, untracked, diverged, tripped, invalid };
const char* point_status_name(PointStatus s);

struct PointResult {
  PointStatus status = PointStatus::invalid;
  RunReport report;   ///< metrics, outcome, verdict (not for an invalid point)
  std::string cause;  ///< empty when tracked
};

/// Runs point k (its scenario through run_scenario(), metrics only). `stop`: as ClosedLoop::run.
PointResult run_point(const SweepSpec& spec, std::size_t k, const std::atomic<bool>* stop = nullptr);

/// results.csv's header line and a point's row (each with its '\n').
std::string sweep_csv_header(const SweepSpec& spec);
std::string sweep_csv_row(const SweepSpec& spec, const SweepPoint& p, const PointResult& r);

/// The point's reproducing command (`base_json`: the path of the sweep's base.json).
std::string point_command(const SweepSpec& spec, const SweepPoint& p, const std::string& base_json,
                          const std::string& out_dir);

/// Runs points first, first + stride, ... (< spec.point_count()) on `jobs` threads (0: every core) and
/// calls on_result(k, result) for each on the calling thread, in point order; on_result returning false,
/// or *stop becoming true, stops the run (points under way finish; no result after a gap is handed
/// over). Memory: a reorder window of a few points per thread. Returns the points handed over.
std::size_t run_points(const SweepSpec& spec, std::size_t first, std::size_t stride, unsigned jobs,
                       const std::atomic<bool>* stop,
                       const std::function<bool(std::size_t, const PointResult&)>& on_result);

struct SweepProgress {
  std::size_t done = 0;     ///< points of this shard finished (resumed ones included)
  std::size_t total = 0;    ///< points of this shard
  std::size_t run_now = 0;  ///< points run by this invocation
  double elapsed_s = 0;     ///< of this invocation
};

struct SweepOptions {
  std::string out_dir;
  unsigned jobs = 0;  ///< 0: every core
  std::size_t shard_index = 0, shard_count = 1;
  bool resume = false;
  const std::atomic<bool>* stop = nullptr;
  /// Called on the calling thread about every 0.2 s and once at the end.
  std::function<void(const SweepProgress&)> progress;
  const char* project_version = "";
};

struct SweepSummary {
  std::string error;  ///< non-empty: nothing (more) was run, the message says why
  bool interrupted = false;
  std::size_t total = 0, done = 0, resumed = 0;  ///< this shard's points, rows written, rows kept
  std::size_t counts[5] = {};                    ///< rows by PointStatus
  double wall_s = 0;
};

/// Runs a sweep (or its shard) into options.out_dir. An existing unfinished sweep of the same spec in
/// the folder is refused unless options.resume (then its complete rows are kept and the rest run).
SweepSummary run_sweep(const SweepSpec& spec, const SweepOptions& options);

/// What a sweep folder's sweep.json says.
struct SweepRunInfo {
  std::string spec_hash;
  std::string status;  ///< running | interrupted | complete
  std::size_t shard_index = 0, shard_count = 1;
  std::size_t total = 0;  ///< points of the whole sweep
  std::size_t shard_points = 0, done = 0;
  std::string spec_json;  ///< the canonical spec (compact JSON text)
};
std::variant<SweepRunInfo, std::string> read_sweep_info(const std::string& dir);
/// The spec of a sweep folder (from its sweep.json).
std::variant<SweepSpec, std::string> sweep_spec_of_dir(const std::string& dir);

/// Joins the shards in `dirs` (each a finished `--shard I/N` of one spec) into out_dir: the results.csv
/// a single run writes, sweep.json and base.json. Refuses shards of other specs, a missing or repeated
/// shard, or an unfinished one; returns an error message or empty.
std::string merge_sweeps(const std::vector<std::string>& dirs, const std::string& out_dir,
                         const char* project_version);

}  // namespace smc::model
