// smc-sim: the headless command line of SMC Workbench.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "app/cli.h"

int main(int argc, char** argv) {
  CLI::App app{"smc-sim - headless simulator of SMC Workbench (induction machine, sliding-mode control)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("smc-sim ") + smc::app::kProjectVersion);
  smc::app::Runner runner;
  smc::app::add_run_command(app, runner);
  smc::app::add_compare_command(app, runner);
  smc::app::add_check_gains_command(app, runner);
  smc::app::add_identify_command(app, runner);
  smc::app::add_commission_command(app, runner);
  smc::app::add_tune_command(app, runner);
  smc::app::add_spectrum_command(app, runner);
  smc::app::add_freqresp_command(app, runner);
  smc::app::add_dol_command(app, runner);
  smc::app::add_steady_command(app, runner);
  smc::app::add_params_command(app, runner);
  smc::app::add_schema_command(app, runner);
  smc::app::add_bench_command(app, runner);
  smc::app::add_sweep_commands(app, runner);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return runner ? runner() : 0;
}
