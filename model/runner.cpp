#include "model/runner.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "model/machine.h"
#include "model/scenario_io.h"
#include "model/sinks.h"

namespace smc::model {

MetricsSink metrics_sink(const Scenario& s) {
  return MetricsSink(static_cast<double>(s.gains.slot_phi_rad_per_s), 2e-3, step_move(s.reference));
}

RunReport run_scenario(const Scenario& s, SampleSink* extra, const std::atomic<bool>* stop) {
  RunReport r;
  MetricsSink metrics = metrics_sink(s);
  FanOutSink fan(extra ? std::vector<SampleSink*>{&metrics, extra} : std::vector<SampleSink*>{});
  const auto t0 = std::chrono::steady_clock::now();
  ClosedLoop loop(s);
  // Metrics alone: the closed loop's metrics path (no samples built, no fan-out).
  r.outcome = extra ? loop.run(fan, stop) : loop.run(metrics, stop);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.metrics = metrics.metrics();
  r.simulated_s = r.outcome.t_end_s - start_time_s(s);
  r.verdict = r.outcome.fault ? r.outcome.fault->message : tracking_verdict(r.metrics);
  if (!r.outcome.fault && !r.verdict.empty()) r.verdict += load_capacity_note(s);
  return r;
}

std::string load_capacity_note(const Scenario& s) {
  const auto cond = load_condition(s.load);
  if (cond != LoadCondition::dc_load) return {};
  const double Kt = torque_constant_N_m_per_A(s.plant, static_cast<double>(s.drive.i_dse_ref_A));
  const double needed_A = std::abs(s.load.T0_N_m) * (1.0 + s.load.ripple_ratio) / Kt;
  const auto& g = s.gains;
  // The controller's own output bound (its registry entry), when it is below the shared limit.
  const auto& info = control::controller_info(s.controller);
  double bound_A = g.i_q_limit_A;
  const char* which = "i_q_limit_A";
  if (static_cast<double>(g.*info.bound) < bound_A) {
    bound_A = g.*info.bound;
    for (const auto& row : control::controller_gain_table())
      if (row.field == info.bound) which = row.spec.key;
  }
  if (needed_A <= bound_A) return {};
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "; holding the DC load of %.3g N m (with ripple) needs about %.3g A of i*_qse, above the "
                "controller's %.3g A output bound (%s)",
                std::abs(s.load.T0_N_m) * (1.0 + s.load.ripple_ratio), needed_A, bound_A, which);
  return buf;
}

std::string run_report_json(const Scenario& s, const RunReport& r, const char* project_version) {
  using nlohmann::json;
  json doc;
  doc["status"] = "finished";
  doc["project_version"] = project_version;
  doc["scenario"] = json::parse(scenario_to_json(s));
  json m;
  for (const auto& f : kMetricFields) m[f.key] = r.metrics.*(f.field);
  doc["metrics"] = m;
  const char* end = r.outcome.end == RunOutcome::End::completed ? "completed"
                    : r.outcome.end == RunOutcome::End::stopped ? "stopped"
                    : r.outcome.end == RunOutcome::End::tripped ? "tripped"
                                                                : "diverged";
  doc["outcome"] = {{"end", end}, {"t_end_s", r.outcome.t_end_s}, {"samples", r.metrics.samples}};
  if (r.outcome.fault) doc["outcome"]["fault"] = r.outcome.fault->message;
  doc["verdict"] = r.verdict.empty() ? "tracked" : r.verdict;
  doc["wall_time_s"] = r.wall_s;
  doc["simulated_s"] = r.simulated_s;
  return doc.dump(2) + "\n";
}

std::string run_in_progress_json(const Scenario& s, const char* project_version) {
  using nlohmann::json;
  json doc;
  doc["status"] = "in_progress";
  doc["project_version"] = project_version;
  doc["scenario"] = json::parse(scenario_to_json(s));
  return doc.dump(2) + "\n";
}

}  // namespace smc::model
