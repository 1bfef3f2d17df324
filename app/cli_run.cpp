// `smc-sim run`: one closed-loop run of a scenario -> DIR/samples.csv and DIR/run.json.
//
// A killed run must not leave a report that describes other samples: run.json is replaced (atomically:
// a temporary file, fsync, rename, fsync of the folder) by an "in_progress" report before samples.csv
// is truncated, and by the final report only after samples.csv is complete on disk. A reader sees
// either a finished report matching samples.csv, or "status": "in_progress".
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "app/scenario_args.h"
#include "io/file.h"
#include "model/runner.h"
#include "model/scenario_io.h"
#include "model/sinks.h"

namespace smc::app {

using io::write_file_atomic;

namespace {

// Bytes of samples.csv per sample, for the free-space check: the paper run writes 301, a 600 s run
// 306 (26 columns of up to 17 significant digits); 10 % more, for values with longer exponents.
constexpr double kCsvBytesPerSample = 340.0;

// Refuses a run whose samples would not fit on the output's file system (a 600 s run writes about
// 1 GB), before anything is written; returns an error message or empty.
std::string check_free_space(const std::filesystem::path& dir, const model::Scenario& s) {
  std::error_code ec;
  const auto info = std::filesystem::space(dir, ec);
  if (ec) return {};  // unknown: the writes themselves report a full disk
  const double samples = std::ceil(s.sim.duration_s * model::output_rate_Hz(s));
  const double need_B = samples * kCsvBytesPerSample + 65536.0;  // + run.json
  if (static_cast<double>(info.available) >= need_B) return {};
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "not enough free space in '%s': the run writes about %.1f MB (%.0f samples of about %.0f "
                "bytes), %.1f MB are available; free space, or shorten sim.duration_s or raise "
                "sim.output_divider",
                dir.string().c_str(), need_B / 1e6, samples, kCsvBytesPerSample,
                static_cast<double>(info.available) / 1e6);
  return buf;
}

struct RunOptions {
  ScenarioArgs scenario;
  std::string out_dir;
};

int run_run(const RunOptions& o) {
  auto s = resolve_scenario(o.scenario);
  if (!s) return 2;
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) {
    std::cerr << "error: cannot create '" << o.out_dir << "': " << ec.message() << "\n";
    return 1;
  }
  const auto dir = std::filesystem::path(o.out_dir);
  if (auto e = check_free_space(dir, *s); !e.empty()) {
    std::cerr << "error: " << e << "\n";
    return 1;
  }
  if (auto e = write_file_atomic(dir / "run.json", model::run_in_progress_json(*s, kProjectVersion));
      !e.empty()) {
    std::cerr << "error: " << e << "\n";
    return 1;
  }
  // A run that could not write its samples has no report at all (not one "in progress" for ever).
  const auto failed = [&](const std::string& e) {
    std::cerr << "error: " << e << "\n";
    std::filesystem::remove(dir / "run.json", ec);
    return 1;
  };
  model::CsvSink csv((dir / "samples.csv").string());
  if (!csv.error().empty()) return failed(csv.error());
  const auto report = model::run_scenario(*s, &csv);
  if (!csv.error().empty()) return failed(csv.error());
  if (auto e = write_file_atomic(dir / "run.json", model::run_report_json(*s, report, kProjectVersion));
      !e.empty()) {
    std::cerr << "error: " << e << "\n";
    return 1;
  }
  const auto& m = report.metrics;
  // Name what actually ran: --controller/--condition may differ from the scenario's name, and a run
  // that completed without tracking must not read as a success.
  const bool completed = report.outcome.end == model::RunOutcome::End::completed;
  const char* status = report.outcome.fault     ? "diverged"
                       : !completed             ? "stopped"
                       : report.verdict.empty() ? "completed"
                                                : "completed, TRACKING LOST";
  const auto condition = model::load_condition(s->load);
  std::printf(
      "%s (%s, %s): %s, max |theta_err| %.4g rad, max |omega_err| %.4g rad/s, max |i*_qse| %.3g A, "
      "%.3g s simulated in %.3g s\n",
      s->name.c_str(), control::controller_name(s->controller), model::load_condition_name(condition), status,
      m.theta_err_max_rad, m.omega_err_max_rad_per_s, m.i_qse_ref_max_A, report.simulated_s, report.wall_s);
  if (model::step_move(s->reference)) {
    // NaN (not reached) prints as "nan": the run ended before the response got there.
    std::printf(
        "step response: rise (10-90 %%) %.4g s, overshoot %.4g %%, settling (%g %%) %.4g s, "
        "steady-state error %.4g rad\n",
        m.step_rise_time_s, m.step_overshoot_pct, 100 * model::kSettlingBand, m.step_settling_time_s,
        m.step_steady_error_rad);
  }
  if (!report.verdict.empty()) {
    std::cerr << (report.outcome.fault ? "error: " : "warning: ") << report.verdict << "\n";
    return report.outcome.fault ? 3 : 4;
  }
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<RunOptions>();
  auto* cmd =
      app.add_subcommand("run", "Run a closed-loop scenario; writes DIR/samples.csv and DIR/run.json");
  add_scenario_options(cmd, o->scenario);
  cmd->add_option("--out", o->out_dir, "Output directory")->required();
  cmd->callback([o, &runner] { runner = [o] { return run_run(*o); }; });
}

}  // namespace smc::app
