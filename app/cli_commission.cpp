// `smc-sim commission [SCENARIO] [--machine-set group.key=value ...] --out DIR`: the commissioning
// tests (control/ident_sequence.h, ident.commission: offsets, rotate) in the simulator on a machine
// that differs from the scenario by the --machine-set changes (the installation's faults: sensor
// offsets, a reversed encoder, other lines, pole pairs, swapped phases), one DIR/<test>/samples.csv +
// run.json each (the scenario as the user knows it), then the verdicts (identify/commission.h):
// DIR/commission.json and a table. Exit 0 every check passes, 1 a check fails or is inconclusive
// (or a test did not complete), 2 bad input.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "app/scenario_args.h"
#include "identify/commission.h"
#include "model/scenario_io.h"

namespace smc::app {
namespace {

struct CommissionCliOptions {
  ScenarioArgs scenario;
  std::vector<std::string> machine_sets;
  std::string out_dir;
};

int run_commission(const CommissionCliOptions& o) {
  const auto told = resolve_scenario(o.scenario);
  if (!told) return 2;
  model::Scenario machine = *told;
  for (const auto& kv : o.machine_sets)
    if (auto err = model::apply_scenario_override(machine, kv)) {
      std::cerr << "error: --machine-set: " << *err << "\n";
      return 2;
    }
  if (const auto errors = model::validate_scenario(machine); !errors.empty()) {
    std::cerr << "error: --machine-set: " << errors.front() << "\n";
    return 2;
  }
  for (const auto test : identify::kCommissionTests) {
    const char* name = control::kCommissionTestNames.names[static_cast<int>(test)];
    const model::Scenario s = identify::commission_test_scenario(*told, test);
    if (const auto errors = model::validate_scenario(s); !errors.empty()) {
      std::cerr << "error: test " << name << ": " << errors.front() << "\n";
      return 2;
    }
    if (!run_test_folder(name, s, machine, std::filesystem::path(o.out_dir) / name)) return 1;
  }
  const identify::CommissionReport r = identify::commission_folder(o.out_dir);
  if (!r.error.empty()) {
    std::cerr << "error: " << r.error << "\n";
    return 1;
  }
  std::printf("%s", identify::commission_table(r.checks).c_str());
  std::printf("wrote %s/commission.json\n", o.out_dir.c_str());
  return identify::all_pass(r.checks) ? 0 : 1;
}

}  // namespace

void add_commission_command(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<CommissionCliOptions>();
  auto* cmd = app.add_subcommand(
      "commission",
      "Run the commissioning tests (offsets: PWM off; rotate: an open-loop rotating current) in the "
      "simulator "
      "and check current-sensor offsets, encoder direction and lines, pole pairs and phase order against the "
      "drive's configuration; DIR/commission.json and a table; exit 0 all pass, 1 a check fails or is "
      "inconclusive, 2 bad input");
  add_scenario_options(cmd, o->scenario);
  cmd->add_option(
      "--machine-set", o->machine_sets,
      "The simulated installation differs from the scenario by this (group.key=value, repeatable; "
      "the checks do not see it), e.g. sensors.current_offset_b_A=0.4, sensors.encoder_direction=-1, "
      "inverter.motor_phase_order=1, plant.pole_pairs=3, sensors.encoder_lines=1000");
  cmd->add_option("--out", o->out_dir, "Output directory")->required();
  cmd->callback([o, &runner] { runner = [o] { return run_commission(*o); }; });
}

}  // namespace smc::app
