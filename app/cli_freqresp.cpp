// `smc-sim freqresp`: the frequency response of the current or the speed loop (model::analyse_loop, the
// same computation as the workbench's Frequency response dock).
//
// Input: a scenario (a JSON file or `paper`: simulated with its excitation; with none, a chirp), or a
// run's samples (RUN_DIR, samples.csv, a hardware recording): then the excitation and the rates are the
// scenario's of --scenario, else of the run.json beside the file (smc-sim run and smc-link run write
// it), else the paper scenario's; --set overrides either (e.g. excite.f1_Hz=1000).
// Output: DIR/freqresp.csv (model::freq_response_csv), DIR/freqresp.json (bandwidth, margins, the
// scenario), one summary line on stdout.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/sample_table.h"
#include "io/file.h"
#include "model/freq_response.h"
#include "model/runner.h"
#include "model/scenario_io.h"
#include "model/sinks.h"

namespace smc::app {
namespace {

struct FreqRespOptions {
  std::string input;
  std::string loop;    // "" : the scenario's excite.loop
  std::string signal;  // "" : the scenario's excite.signal (a simulation without one: chirp)
  std::string scenario;
  std::vector<std::string> sets;
  std::string window = "hann";
  std::size_t segment = 0;
  double min_coherence = 0.8;
  double from_s = -std::numeric_limits<double>::infinity();
  double to_s = std::numeric_limits<double>::infinity();
  std::string out;
};

bool is_scenario_input(const std::string& in) {
  const std::filesystem::path p(in);
  return in == "paper" || p.extension() == ".json";
}

// The run.json beside a samples file or in a run directory: its "scenario", if any.
std::optional<std::string> run_json_scenario(const std::string& input) {
  std::filesystem::path p(input);
  std::error_code ec;
  const auto dir = std::filesystem::is_directory(p, ec) ? p : p.parent_path();
  std::ifstream in(dir / "run.json", std::ios::binary);
  if (!in) return std::nullopt;
  std::stringstream buf;
  buf << in.rdbuf();
  const auto doc = nlohmann::json::parse(buf.str(), nullptr, false);
  if (doc.is_discarded() || !doc.is_object() || !doc.contains("scenario")) return std::nullopt;
  return doc["scenario"].dump();
}

// The base scenario (see the file comment), with the overrides; prints why on failure.
std::optional<model::Scenario> base_scenario(const FreqRespOptions& o, bool simulate) {
  model::Scenario s = model::paper_scenario();
  const std::string file = simulate ? o.input : o.scenario;
  if (!file.empty() && file != "paper") {
    auto r = model::load_scenario_file(file);
    if (auto* e = std::get_if<std::string>(&r)) {
      std::cerr << "error: " << *e << "\n";
      return std::nullopt;
    }
    s = std::get<model::Scenario>(std::move(r));
  } else if (!simulate) {
    if (const auto text = run_json_scenario(o.input)) {
      auto r = model::scenario_from_json(*text);
      if (auto* e = std::get_if<std::string>(&r)) {
        std::cerr << "error: the scenario of the run.json beside " << o.input << ": " << *e << "\n";
        return std::nullopt;
      }
      s = std::get<model::Scenario>(std::move(r));
    }
  }
  for (const auto& kv : o.sets)
    if (auto err = model::apply_scenario_override(s, kv)) {
      std::cerr << "error: " << *err << "\n";
      return std::nullopt;
    }
  if (!o.signal.empty()) {
    if (auto err = model::apply_scenario_override(s, "excite.signal=" + o.signal)) {
      std::cerr << "error: --signal: " << *err << "\n";
      return std::nullopt;
    }
  } else if (simulate && control::excite_signal(s.excite) == control::ExciteSignal::off) {
    s.excite.signal = static_cast<control::real_t>(control::ExciteSignal::chirp);
  }
  if (!o.loop.empty())
    if (auto err = model::apply_scenario_override(s, "excite.loop=" + o.loop)) {
      std::cerr << "error: --loop: " << *err << "\n";
      return std::nullopt;
    }
  if (const auto errors = model::validate_scenario(s); !errors.empty()) {
    for (const auto& e : errors) std::cerr << "error: " << e << "\n";
    return std::nullopt;
  }
  return s;
}

nlohmann::ordered_json crossing_json(const model::Crossing& c, const char* unit) {
  if (!c.found) return nullptr;
  return {{"f_Hz", c.f_Hz}, {std::string("value_") + unit, c.value}};
}

int run_freqresp(const FreqRespOptions& o) {
  const auto window = window_option(o.window);
  if (!window) return 2;
  if (!(o.min_coherence >= 0.0 && o.min_coherence <= 1.0)) {
    std::cerr << "error: --min-coherence " << o.min_coherence << " is outside [0, 1]\n";
    return 2;
  }
  if (o.segment != 0 && (o.segment < model::kMinFreqResponseSegment || (o.segment & (o.segment - 1)) != 0)) {
    std::cerr << "error: --segment " << o.segment << " is not a power of two of at least "
              << model::kMinFreqResponseSegment << " (or 0: about N/4)\n";
    return 2;
  }
  const bool simulate = is_scenario_input(o.input);
  const auto s = base_scenario(o, simulate);
  if (!s) return 2;
  if (control::excite_signal(s->excite) == control::ExciteSignal::off) {
    std::cerr
        << "error: the run's scenario has no excitation (excite.signal = off): give the one it ran with, "
           "--scenario FILE or --set excite.signal=chirp|prbs (and its excite.* values)\n";
    return 2;
  }
  model::FreqResponseOptions fo;
  fo.segment = o.segment;
  fo.window = *window;
  fo.min_coherence = o.min_coherence;
  fo.from_s = o.from_s;
  fo.to_s = o.to_s;
  const auto loop = control::excite_loop(s->excite);
  const double T_pos = model::position_period_s(*s);
  model::FreqResponse r;
  if (simulate) {
    model::RecorderSink rec;
    const auto report = model::run_scenario(*s, &rec);
    if (report.outcome.end == model::RunOutcome::End::diverged) {
      std::cerr << "error: " << (report.outcome.fault ? report.outcome.fault->message : "the run diverged")
                << "\n";
      return 3;
    }
    r = model::analyse_samples(loop, rec.samples, s->excite, T_pos, fo);
  } else {
    SampleTable t;
    const std::vector<std::string> cols = {"i_qse_ref", "i_qse", "omega"};
    if (const std::string e = read_sample_table(o.input, cols, {"the column", "the column", "the column"}, t);
        !e.empty()) {
      std::cerr << "error: " << e << "\n";
      return 2;
    }
    r = model::analyse_loop(loop, t.t_s, t.values[0], t.values[1], t.values[2], s->excite, T_pos, fo);
  }
  if (!r.error.empty()) {
    std::cerr << "error: " << r.error << "\n";
    return 2;
  }
  if (!o.out.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.out, ec);
    nlohmann::ordered_json j;
    j["format"] = "smc-sim freqresp";
    j["version"] = 1;
    j["loop"] = loop == control::ExciteLoop::speed ? "speed" : "current";
    j["bandwidth_Hz"] = r.bandwidth.found ? nlohmann::ordered_json(r.bandwidth.f_Hz) : nullptr;
    j["gain_margin"] = crossing_json(r.gain_margin, "dB");
    j["phase_margin"] = crossing_json(r.phase_margin, "deg");
    j["resolution_Hz"] = r.resolution_Hz;
    j["segments"] = r.segments;
    j["summary"] = model::freq_response_summary(r);
    j["scenario"] = nlohmann::ordered_json::parse(model::scenario_to_json(*s));
    for (const auto& [name, text] :
         {std::pair<std::string, std::string>{"freqresp.csv", model::freq_response_csv(r)},
          {"freqresp.json", j.dump(2) + "\n"}})
      if (auto e = io::write_file_atomic(std::filesystem::path(o.out) / name, text); !e.empty()) {
        std::cerr << "error: " << e << "\n";
        return 1;
      }
  }
  std::cout << model::freq_response_summary(r) << "\n";
  return 0;
}

}  // namespace

void add_freqresp_command(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<FreqRespOptions>();
  auto* cmd = app.add_subcommand(
      "freqresp",
      "Frequency response (Bode) of the current or speed loop: bandwidth, gain and phase margins");
  cmd->add_option("input", o->input,
                  "SCENARIO.json or 'paper' (simulated with the excitation), or RUN_DIR / samples.csv / "
                  "recording.csv (analysed)")
      ->required();
  cmd->add_option("--loop", o->loop, "current or speed (default: the scenario's excite.loop)");
  cmd->add_option("--signal", o->signal,
                  "chirp or prbs (default: the scenario's excite.signal; simulated: chirp)");
  cmd->add_option("--scenario", o->scenario,
                  "For samples: the scenario they ran with (default: the run.json beside them, else paper)");
  cmd->add_option("--set", o->sets, "Override a scenario parameter, e.g. excite.f1_Hz=1000 (repeatable)");
  std::string windows;
  for (const char* n : model::kWindowNames) windows += std::string(windows.empty() ? "" : ", ") + n;
  cmd->add_option("--window", o->window, "Welch window: " + windows)->capture_default_str();
  cmd->add_option("--segment", o->segment,
                  "Samples per Welch segment, a power of two >= 64 (default 0: about N/4)");
  cmd->add_option("--min-coherence", o->min_coherence,
                  "Points below this coherence (0..1) are flagged and not used")
      ->capture_default_str();
  cmd->add_option("--from", o->from_s,
                  "Start of the analysed time range [s] (default: the excitation's start)");
  cmd->add_option("--to", o->to_s, "End of the analysed time range [s] (default: the excitation's end)");
  cmd->add_option("--out", o->out, "Write DIR/freqresp.csv and DIR/freqresp.json");
  cmd->callback([o, &runner] { runner = [o] { return run_freqresp(*o); }; });
}

}  // namespace smc::app
