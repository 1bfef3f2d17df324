// `smc-sim identify DIR|RECORDING... [--fit KEYS] [--scenario FILE] --out DIR2`: the plant's
// parameters from recorded runs (identify/identify.h) -> DIR2/identified.json, DIR2/scenario.json
// (the base scenario with the estimates: plant and drive.est_*) and DIR2/residuals_N.csv per run.
// `smc-sim identify --run-tests [--tests dc,ac,no_load,coast] [--machine-set plant.K=V ...] --out DIR`
// first runs the identification tests (control/ident_sequence.h) in the simulator on the scenario's
// machine (with the --machine-set changes, which the fit does not see), one DIR/<test>/samples.csv +
// run.json each (the scenario as the user knows it), then fits them all. A folder of such test
// folders (DIR, also smc-link identify's: DIR/<test>/recording.csv + run.json) may be given as one
// input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "app/scenario_args.h"
#include "identify/identify.h"
#include "identify/validate.h"
#include "io/csv.h"
#include "io/file.h"
#include "model/runner.h"
#include "model/scenario_io.h"
#include "model/sinks.h"

namespace smc::app {
using io::write_file_atomic;

bool run_test_folder(const std::string& name, const model::Scenario& s, const model::Scenario& machine,
                     const std::filesystem::path& dir) {
  const model::Scenario m = identify::on_machine(s, machine);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  model::CsvSink csv((dir / "samples.csv").string());
  const auto report = model::run_scenario(m, &csv);
  if (!csv.error().empty()) {
    std::cerr << "error: " << csv.error() << "\n";
    return false;
  }
  if (report.outcome.end != model::RunOutcome::End::completed) {
    std::cerr << "error: test " << name << " did not complete: "
              << (report.outcome.fault ? report.outcome.fault->message : std::string("stopped")) << "\n";
    return false;
  }
  if (auto e = write_file_atomic(dir / "run.json", model::run_report_json(s, report, kProjectVersion));
      !e.empty()) {
    std::cerr << "error: " << e << "\n";
    return false;
  }
  return true;
}

namespace {

struct IdentifyCliOptions {
  std::vector<std::string> inputs;
  std::vector<std::string> fit;
  ScenarioArgs scenario;
  bool scenario_given = false;
  std::string out_dir;
  int max_iterations = 40;
  bool run_tests = false;
  std::vector<std::string> tests{"dc", "ac", "no_load", "coast"};
  std::vector<std::string> machine_sets;
  std::vector<std::string> noise;     ///< CHANNEL=SD
  std::vector<std::string> validate;  ///< recordings to compare before/after on
  ScenarioArgs validate_scenario;     ///< for --validate recordings without a scenario of their own
  bool validate_scenario_given = false;
};

// --noise theta=1e-4: the configured white noise of each named channel; false after an error.
bool parse_noise(const std::vector<std::string>& given, std::array<double, identify::kFitChannelCount>& sd) {
  for (const auto& kv : given) {
    const auto eq = kv.find('=');
    const std::string name = kv.substr(0, eq);
    std::size_t c = 0;
    while (c < identify::kFitChannelCount && name != identify::kFitChannels[c]) ++c;
    double v = 0;
    if (eq == std::string::npos || c == identify::kFitChannelCount ||
        !io::parse_number(std::string_view(kv).substr(eq + 1), v) || !std::isfinite(v) || v < 0) {
      std::cerr << "error: --noise " << kv
                << ": give CHANNEL=SD, a channel of theta, omega, i_dse, i_qse, v_dse, v_qse and a standard "
                   "deviation >= 0 in its unit\n";
      return false;
    }
    sd[c] = v;
  }
  return true;
}

// Runs each identification test on the machine; returns the run folders, or empty after an error.
std::vector<std::string> run_tests(const IdentifyCliOptions& o, const model::Scenario& told) {
  model::Scenario machine = told;
  for (const auto& kv : o.machine_sets)
    if (auto err = model::apply_scenario_override(machine, kv)) {
      std::cerr << "error: --machine-set: " << *err << "\n";
      return {};
    }
  std::vector<std::string> dirs;
  for (const auto& name : o.tests) {
    std::size_t k = 0;
    if (!control::find_name(control::kIdentTestNames, name, k) || k == 0) {
      std::cerr << "error: --tests: '" << name << "' is not a test (";
      for (std::size_t i = 1; i < control::kIdentTestNames.count; ++i)
        std::cerr << (i > 1 ? ", " : "") << control::kIdentTestNames.names[i];
      std::cerr << ")\n";
      return {};
    }
    // The run as the user knows it (s, into run.json) and as the machine makes it (m, the samples).
    const model::Scenario s = identify::ident_test_scenario(told, static_cast<control::IdentTest>(k));
    if (const auto errors = model::validate_scenario(s); !errors.empty()) {
      std::cerr << "error: test " << name << ": " << errors.front() << "\n";
      return {};
    }
    const std::filesystem::path dir = std::filesystem::path(o.out_dir) / name;
    if (!run_test_folder(name, s, machine, dir)) return {};
    std::printf("test %s: %.3g s -> %s\n", name.c_str(), s.sim.duration_s, dir.string().c_str());
    dirs.push_back(dir.string());
  }
  return dirs;
}

// A folder of test folders (smc-link identify's or --run-tests' DIR: DIR/<test>/recording.csv or
// samples.csv) stands for its test folders, in the tests' order; any other input stays as it is.
std::vector<std::string> expand_test_folders(const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  for (const auto& in : inputs) {
    std::error_code ec;
    const fs::path dir(in);
    const auto is_run = [&ec](const fs::path& d) {
      return fs::exists(d / "samples.csv", ec) || fs::exists(d / "recording.csv", ec);
    };
    if (!fs::is_directory(dir, ec) || is_run(dir)) {
      out.push_back(in);
      continue;
    }
    const std::size_t before = out.size();
    for (std::size_t k = 1; k < control::kIdentTestNames.count; ++k)
      if (const fs::path d = dir / control::kIdentTestNames.names[k]; is_run(d)) out.push_back(d.string());
    if (out.size() == before) out.push_back(in);  // not a folder of tests: load_recorded_run says why
  }
  return out;
}

int run_identify(const IdentifyCliOptions& o) {
  std::array<double, identify::kFitChannelCount> noise_sd{};
  if (!parse_noise(o.noise, noise_sd)) return 2;
  std::optional<model::Scenario> given;
  if (o.scenario_given) {
    given = resolve_scenario(o.scenario);
    if (!given) return 2;
  }
  std::vector<std::string> inputs = expand_test_folders(o.inputs);
  if (o.run_tests) {
    if (!inputs.empty()) {
      std::cerr << "error: --run-tests makes its own recordings: give no recordings with it\n";
      return 2;
    }
    const model::Scenario told = given ? *given : model::paper_scenario();
    inputs = run_tests(o, told);
    if (inputs.empty()) return 2;
  } else if (inputs.empty()) {
    std::cerr << "error: give recordings (run folders or CSV files), or --run-tests\n";
    return 2;
  }
  std::vector<identify::RecordedRun> runs;
  for (const auto& in : inputs) {
    auto r = identify::load_recorded_run(in, given && !o.run_tests ? &*given : nullptr);
    if (auto* e = std::get_if<std::string>(&r)) {
      std::cerr << "error: " << *e << "\n";
      return 2;
    }
    runs.push_back(std::get<identify::RecordedRun>(std::move(r)));
    if (runs.back().has_gaps)
      std::cerr << "note: " << runs.back().name
                << ": rows are not every position tick (decimated or lost frames): i*_qse is held between "
                   "rows, so the replay is approximate there\n";
  }
  identify::IdentifyOptions opt;
  opt.fit = o.fit;
  // The tests that turn the shaft also give the friction (Coulomb and viscous, at two speeds):
  // whether run here (--run-tests) or recorded on a target (smc-link identify), their scenario says so.
  if (opt.fit.empty() && std::any_of(runs.begin(), runs.end(), [](const identify::RecordedRun& r) {
        const auto t = control::ident_test(r.scenario.ident);
        return t == control::IdentTest::no_load || t == control::IdentTest::coast;
      })) {
    for (const char* k : identify::kDefaultFit) opt.fit.emplace_back(k);
    opt.fit.emplace_back("F_c_N_m");
    opt.fit.emplace_back("F_v_N_m_s_per_rad");
  }
  opt.max_iterations = o.max_iterations;
  opt.configured_noise_sd = noise_sd;
  // The start: the first run's plant (what the drive's scenario says the machine is).
  const model::Scenario& base = runs.front().scenario;
  auto result = identify::identify_plant(runs, base.plant, opt);
  if (auto* e = std::get_if<std::string>(&result)) {
    std::cerr << "error: " << *e << "\n";
    return 2;
  }
  const auto& r = std::get<identify::IdentifyResult>(result);

  std::error_code ec;
  const std::filesystem::path dir(o.out_dir);
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    std::cerr << "error: cannot create '" << o.out_dir << "': " << ec.message() << "\n";
    return 1;
  }
  // The scenario to use next: the base (as the user gave it, else the first run's) with the estimates.
  model::Scenario next = given ? *given : runs.front().as_given;
  next.ident = control::IdentParams{};  // the scenario to use next is not a test
  const model::Scenario identified = identify::identified_scenario(next, r);
  for (const auto& [name, text] :
       {std::pair<std::string, std::string>{"identified.json", identify::identified_json(r)},
        std::pair<std::string, std::string>{"scenario.json", model::scenario_to_json(identified)}})
    if (auto e = write_file_atomic(dir / name, text); !e.empty()) {
      std::cerr << "error: " << e << "\n";
      return 1;
    }
  for (std::size_t j = 0; j < runs.size(); ++j)
    if (auto e = write_file_atomic(dir / ("residuals_" + std::to_string(j + 1) + ".csv"),
                                   identify::residuals_csv(runs[j], r.plant));
        !e.empty()) {
      std::cerr << "error: " << e << "\n";
      return 1;
    }

  // The before/after comparison on other recordings (or the same): each simulated as the drive ran
  // it (its run.json's scenario: reference, controller, drive; else --scenario's), with the plant the
  // fit started from (what was known before) and with the identified one.
  std::vector<identify::Validation> validations;
  std::optional<model::Scenario> vgiven = given;
  if (o.validate_scenario_given) {
    vgiven = resolve_scenario(o.validate_scenario);
    if (!vgiven) return 2;
  }
  for (const auto& path : o.validate) {
    auto rec = identify::load_recorded_run(path, nullptr);
    if (std::holds_alternative<std::string>(rec) && vgiven) rec = identify::load_recorded_run(path, &*vgiven);
    if (auto* e = std::get_if<std::string>(&rec)) {
      std::cerr << "error: --validate: " << *e << "\n";
      return 2;
    }
    const auto& vr = std::get<identify::RecordedRun>(rec);
    auto v = identify::validate_run(vr, base.plant, r.plant, noise_sd);
    if (auto* e = std::get_if<std::string>(&v)) {
      std::cerr << "error: --validate: " << *e << "\n";
      return 2;
    }
    validations.push_back(std::get<identify::Validation>(std::move(v)));
  }
  if (!validations.empty())
    if (auto e = write_file_atomic(dir / "validation.json", identify::validation_json(validations));
        !e.empty()) {
      std::cerr << "error: " << e << "\n";
      return 1;
    }

  std::printf("identified from %zu recording%s (%d iterations, %.3g s):\n", runs.size(),
              runs.size() == 1 ? "" : "s", r.iterations, r.wall_s);
  const auto percent = [](double rel) {
    return std::isfinite(rel) ? io::format_number(100.0 * rel, 2) + " %" : std::string("-");
  };
  for (const auto& p : r.params)
    std::printf("  %-26s %-12s +- %-10s %-9s (start %s)  bound %s (correlated %s)%s\n", p.key.c_str(),
                io::format_number(p.value, 6).c_str(), io::format_number(p.standard_error, 2).c_str(),
                p.unit.c_str(), io::format_number(p.initial, 6).c_str(), percent(p.crlb_relative).c_str(),
                percent(p.crlb_correlated_relative).c_str(), p.at_bound ? "  AT BOUND" : "");
  if (!r.crlb_note.empty()) std::printf("  %s\n", r.crlb_note.c_str());
  for (const auto& run : r.runs) {
    std::printf("  residual RMS of %s (start -> fit):", run.name.c_str());
    for (const auto& c : run.channels)
      std::printf(" %s %s -> %s", c.channel.c_str(), io::format_number(c.initial_rms, 3).c_str(),
                  io::format_number(c.rms, 3).c_str());
    std::printf("\n");
  }
  for (const auto& n : r.notes) std::printf("  note: %s\n", n.c_str());
  for (const auto& v : validations) {
    std::printf(
        "validation on %s (simulated as run; RMS of simulation - recording, before -> after; sensor "
        "noise):\n",
        v.recording.c_str());
    for (const auto& c : v.channels)
      std::printf("  %-9s %s -> %s  (sensor noise %s, in closed loop %s; the recording's RMS %s)\n",
                  c.channel.c_str(), io::format_number(c.rms_before, 3).c_str(),
                  io::format_number(c.rms_after, 3).c_str(), io::format_number(c.noise_sd, 3).c_str(),
                  io::format_number(c.noise_floor, 3).c_str(), io::format_number(c.recorded_rms, 3).c_str());
    for (const auto& n : v.notes) std::printf("  note: %s\n", n.c_str());
  }
  std::printf("wrote %s/identified.json, scenario.json, residuals_*.csv%s\n", o.out_dir.c_str(),
              validations.empty() ? "" : ", validation.json");
  return 0;
}

}  // namespace

void add_identify_command(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<IdentifyCliOptions>();
  auto* cmd = app.add_subcommand(
      "identify",
      "Fit the plant's parameters to recorded runs (output error, Ceres); writes DIR2/identified.json "
      "(values, standard errors, correlations, residual RMS), DIR2/scenario.json (the scenario with the "
      "estimates, plant and drive.est_*) and DIR2/residuals_N.csv");
  cmd->add_option("recordings", o->inputs,
                  "Run folders (smc-sim run: samples.csv + run.json; smc-link identify's DIR/<test>: "
                  "recording.csv + run.json), a folder of test folders (--run-tests' or smc-link identify's "
                  "DIR), or recordings (CSV; smc-link run's recording.csv needs --scenario)");
  cmd->add_flag(
      "--run-tests", o->run_tests,
      "Run the identification tests in the simulator first (DIR/<test>/samples.csv + run.json), then fit");
  cmd->add_option("--tests", o->tests, "With --run-tests: which tests, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option(
      "--machine-set", o->machine_sets,
      "With --run-tests: the simulated machine (plant, inverter, sensors) differs from the scenario by this "
      "(group.key=value, repeatable; the fit does not see it), e.g. plant.R_r_Ohm=0.975");
  cmd->add_option("--fit", o->fit,
                  "Plant keys to fit, comma-separated (default plant.R_s_Ohm,plant.L_ls_H,plant.L_m_H,"
                  "plant.R_r_Ohm,plant.J_kg_m2)")
      ->delimiter(',');
  auto* sc = cmd->add_option("--scenario", o->scenario.scenario,
                             "The scenario the recordings were run with (default: each run.json's); also "
                             "the base of DIR2/scenario.json");
  cmd->add_option("--set", o->scenario.sets, "Override a parameter of --scenario (repeatable)");
  cmd->add_option(
         "--noise", o->noise,
         "White measurement noise of a channel beyond the sensors' quantisation, CHANNEL=SD in its unit "
         "(theta, omega, i_dse, i_qse, v_dse, v_qse; repeatable): it enters the information bound")
      ->delimiter(',');
  cmd->add_option(
      "--validate", o->validate,
      "Then simulate this recording's run (its run.json's scenario, else --scenario: reference, controller, "
      "drive) with the plant the fit started from and with the identified one, and report the RMS difference "
      "of theta_err and i_qse from the recording, before and after (DIR2/validation.json; repeatable)");
  auto* vsc =
      cmd->add_option("--validate-scenario", o->validate_scenario.scenario,
                      "The scenario of --validate recordings that have none beside them (smc-link "
                      "run's recording.csv; default --scenario's), e.g. the one the run was uploaded with");
  cmd->add_option("--validate-set", o->validate_scenario.sets,
                  "Override a parameter of --validate-scenario (repeatable)");
  cmd->add_option("--max-iterations", o->max_iterations, "Solver iterations per pass")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--out", o->out_dir, "Output directory")->required();
  cmd->callback([o, sc, vsc, &runner] {
    o->scenario_given = sc->count() > 0 || !o->scenario.sets.empty();
    o->validate_scenario_given = vsc->count() > 0 || !o->validate_scenario.sets.empty();
    runner = [o] { return run_identify(*o); };
  });
}

}  // namespace smc::app
