#pragma once
// Runs a scenario to completion with the metrics attached, and writes the run report (run.json):
// the resolved scenario, metrics, outcome, verdict, project version and timing.
#include <atomic>
#include <string>

#include "model/closed_loop.h"
#include "model/metrics.h"

namespace smc::model {

struct RunReport {
  Metrics metrics;
  RunOutcome outcome;
  std::string verdict;  ///< empty when the reference was tracked
  double wall_s = 0.0;
  double simulated_s = 0.0;
};

/// The metrics of a run of `s`: phi bounds time_in_boundary, the reference's move the step metrics.
/// Every path that computes a run's metrics (run_scenario, the workbench's worker and recordings) uses it.
MetricsSink metrics_sink(const Scenario& s);

/// Validates nothing: the scenario must be valid. `extra` (may be null) receives every sample too.
RunReport run_scenario(const Scenario& s, SampleSink* extra = nullptr,
                       const std::atomic<bool>* stop = nullptr);

/// When a DC load needs more torque current than the controller can command, says so (else empty).
std::string load_capacity_note(const Scenario& s);

/// run.json text for a finished run ("status": "finished").
std::string run_report_json(const Scenario& s, const RunReport& r, const char* project_version);

/// run.json text while a run is in progress ("status": "in_progress", the scenario, no results): what a
/// reader finds next to a samples.csv cut off by a killed run.
std::string run_in_progress_json(const Scenario& s, const char* project_version);

}  // namespace smc::model
