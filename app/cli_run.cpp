// `smc-sim run`: one closed-loop run of a scenario -> DIR/samples.csv and DIR/run.json.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "app/scenario_args.h"
#include "model/runner.h"
#include "model/scenario_io.h"
#include "model/sinks.h"

namespace smc::app {
namespace {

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
  model::CsvSink csv((dir / "samples.csv").string());
  if (!csv.error().empty()) {
    std::cerr << "error: " << csv.error() << "\n";
    return 1;
  }
  const auto report = model::run_scenario(*s, &csv);
  if (!csv.error().empty()) {
    std::cerr << "error: " << csv.error() << "\n";
    return 1;
  }
  const std::string json = model::run_report_json(*s, report, kProjectVersion);
  const auto tmp = dir / "run.json.tmp";
  {
    std::ofstream f(tmp);
    f << json;
    if (!f) {
      std::cerr << "error: cannot write '" << tmp.string() << "'\n";
      return 1;
    }
  }
  std::filesystem::rename(tmp, dir / "run.json", ec);
  if (ec) {
    std::cerr << "error: cannot write '" << (dir / "run.json").string() << "': " << ec.message() << "\n";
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
  const auto condition = static_cast<model::LoadCondition>(static_cast<int>(s->load.condition));
  std::printf(
      "%s (%s, %s): %s, max |theta_err| %.4g rad, max |omega_err| %.4g rad/s, max |i*_qse| %.3g A, "
      "%.3g s simulated in %.3g s\n",
      s->name.c_str(), control::controller_name(s->controller), model::load_condition_name(condition), status,
      m.theta_err_max_rad, m.omega_err_max_rad_per_s, m.i_qse_ref_max_A, report.simulated_s, report.wall_s);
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
