// The scenarios and files around a fit (identify.h): the test scenarios, the drive on the user's
// machine, the identified scenario, identified.json and the residuals' CSV.
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <string_view>

#include "control/ident_sequence.h"
#include "identify/identify.h"
#include "identify/replay.h"
#include "io/csv.h"
#include "model/sample.h"
#include "model/scenario.h"

namespace smc::identify {

model::Scenario ident_test_scenario(const model::Scenario& base, control::IdentTest test) {
  model::Scenario s = base;
  s.ident.test = static_cast<control::real_t>(static_cast<int>(test));
  s.sim.duration_s = static_cast<double>(control::ident_duration_s(s.ident));
  s.sim.initially_fluxed = control::ident_starts_fluxed(test) ? 1.0 : 0.0;
  s.name = base.name + "-" + control::kIdentTestNames.names[static_cast<int>(test)];
  return s;
}

model::Scenario on_machine(const model::Scenario& s, const model::Scenario& machine) {
  model::Scenario m = s;
  m.drive = model::effective_drive(s);
  m.sim.estimates_follow_plant = 0.0;
  m.plant = machine.plant;
  m.inverter = machine.inverter;
  m.sensors = machine.sensors;
  return m;
}

model::Scenario identified_scenario(const model::Scenario& base, const IdentifyResult& r) {
  model::Scenario s = base;
  s.plant = r.plant;
  model::Scenario following = s;
  following.sim.estimates_follow_plant = 1.0;
  s.drive = model::effective_drive(following);  // est_* from the plant; nothing else changes
  return s;
}

std::string identified_json(const IdentifyResult& r) {
  nlohmann::ordered_json o;
  o["format"] = "smc-workbench-identification";
  o["version"] = 1;
  nlohmann::ordered_json params = nlohmann::ordered_json::object();
  for (const auto& p : r.params)
    params[p.key] = {{"value", p.value},      {"standard_error", p.standard_error},
                     {"initial", p.initial},  {"unit", p.unit},
                     {"lower", p.lower},      {"upper", p.upper},
                     {"at_bound", p.at_bound}};
  for (const auto& p : r.params) {
    const auto or_null = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nullptr; };
    params[p.key]["crlb"] = or_null(p.crlb_relative);
    params[p.key]["crlb_correlated"] = or_null(p.crlb_correlated_relative);
  }
  o["parameters"] = params;
  nlohmann::ordered_json keys = nlohmann::ordered_json::array();
  for (const auto& p : r.params) keys.push_back(p.key);
  o["correlation"] = {{"keys", keys}, {"matrix", r.correlation}};
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (const auto& run : r.runs) {
    nlohmann::ordered_json j;
    j["recording"] = run.name;
    j["rows"] = run.rows;
    for (const auto& c : run.channels)
      j[c.channel] = {{"rms", c.rms},
                      {"initial_rms", c.initial_rms},
                      {"measured_rms", c.measured_rms},
                      {"noise_sd", c.noise.sd},
                      {"noise", c.noise.what},
                      {"counted", c.noise.counted},
                      {"tau", c.tau}};
    runs.push_back(j);
  }
  o["residual_rms"] = runs;
  o["sigma"] = r.sigma;
  o["notes"] = r.notes;
  if (!r.crlb_note.empty()) o["crlb_note"] = r.crlb_note;
  o["solver"] = {{"iterations", r.iterations}, {"summary", r.termination}, {"wall_s", r.wall_s}};
  return o.dump(2) + "\n";
}

std::string residuals_csv(const RecordedRun& run, const model::PlantParams& plant) {
  ChannelData sim;
  std::string why;
  const bool ok = replay_run(run, plant, sim, why);
  std::string text;
  io::CsvWriter w(text);
  const double T_pos = static_cast<double>(run.scenario.drive.position_divider) /
                       static_cast<double>(run.scenario.drive.f_current_Hz);
  w.field("t [s]");
  for (std::size_t c = 0; c < kFitChannelCount; ++c) {
    if (!run.has[c]) continue;
    std::string unit;
    for (const auto& col : model::kSampleColumns)
      if (std::string_view(col.name) == kFitChannels[c]) unit = col.unit;
    for (const char* part : {"_meas", "_sim", "_res"})
      w.field(std::string(kFitChannels[c]) + part + " [" + unit + "]");
  }
  w.end_row();
  const std::size_t n = ok ? run.rows() : sim[0].size();
  const double t_start = model::start_time_s(run.scenario);
  for (std::size_t i = 0; i < n; ++i) {
    w.number(t_start + static_cast<double>(run.tick[i]) * T_pos);
    for (std::size_t c = 0; c < kFitChannelCount; ++c) {
      if (!run.has[c]) continue;
      w.number(run.measured[c][i]).number(sim[c][i]).number(sim[c][i] - run.measured[c][i]);
    }
    w.end_row();
  }
  return text;
}

}  // namespace smc::identify
