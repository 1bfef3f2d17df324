#include "model/runner.h"

#include <chrono>
#include <nlohmann/json.hpp>

#include "model/scenario_io.h"
#include "model/sinks.h"

namespace smc::model {

RunReport run_scenario(const Scenario& s, SampleSink* extra, const std::atomic<bool>* stop) {
  RunReport r;
  MetricsSink metrics(static_cast<double>(s.gains.slot_phi_rad_per_s));
  std::vector<SampleSink*> sinks{&metrics};
  if (extra) sinks.push_back(extra);
  FanOutSink fan(sinks);
  const auto t0 = std::chrono::steady_clock::now();
  ClosedLoop loop(s);
  r.outcome = loop.run(fan, stop);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.metrics = metrics.metrics();
  r.simulated_s = r.outcome.t_end_s - start_time_s(s);
  r.verdict = r.outcome.fault ? r.outcome.fault->message : tracking_verdict(r.metrics);
  return r;
}

std::string run_report_json(const Scenario& s, const RunReport& r, const char* project_version) {
  using nlohmann::json;
  json doc;
  doc["project_version"] = project_version;
  doc["scenario"] = json::parse(scenario_to_json(s));
  json m;
  for (const auto& f : kMetricFields) m[f.key] = r.metrics.*(f.field);
  doc["metrics"] = m;
  const char* end = r.outcome.end == RunOutcome::End::completed ? "completed"
                    : r.outcome.end == RunOutcome::End::stopped ? "stopped"
                                                                : "diverged";
  doc["outcome"] = {{"end", end}, {"t_end_s", r.outcome.t_end_s}, {"samples", r.metrics.samples}};
  if (r.outcome.fault) doc["outcome"]["fault"] = r.outcome.fault->message;
  doc["verdict"] = r.verdict.empty() ? "tracked" : r.verdict;
  doc["wall_time_s"] = r.wall_s;
  doc["simulated_s"] = r.simulated_s;
  return doc.dump(2) + "\n";
}

}  // namespace smc::model
