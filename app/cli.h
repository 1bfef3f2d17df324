#pragma once
// Subcommands of smc-sim. Each registers its options on the CLI11 app and returns a runner that is
// called after parsing; runners return the process exit code and write errors to stderr.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "model/plant_params.h"
#include "model/scenario.h"

namespace smc::app {

using Runner = std::function<int()>;

inline constexpr const char* kProjectVersion = SMC_VERSION;  // from CMake project()

void add_dol_command(CLI::App& app, Runner& runner);
void add_steady_command(CLI::App& app, Runner& runner);
void add_params_command(CLI::App& app, Runner& runner);
void add_schema_command(CLI::App& app, Runner& runner);
void add_bench_command(CLI::App& app, Runner& runner);
void add_run_command(CLI::App& app, Runner& runner);
void add_compare_command(CLI::App& app, Runner& runner);
void add_check_gains_command(CLI::App& app, Runner& runner);
void add_identify_command(CLI::App& app, Runner& runner);
void add_tune_command(CLI::App& app, Runner& runner);
void add_commission_command(CLI::App& app, Runner& runner);

/// Runs test scenario `s` (as the user knows it) on `machine` (identify::on_machine) into
/// dir/samples.csv + dir/run.json (with `s`); false after printing why (not completed, not written).
bool run_test_folder(const std::string& name, const model::Scenario& s, const model::Scenario& machine,
                     const std::filesystem::path& dir);

/// Prints the eq. 8 check of the scenario's super-twisting gains with the bounds estimated from the
/// model (gamma with a relative band), without and with the Coulomb/static term (smc-sim check-gains).
void print_eq8_check(const model::Scenario& s, double gamma_uncertainty);
/// `sweep`, `merge` and `robust` (app/cli_sweep.cpp).
void add_sweep_commands(CLI::App& app, Runner& runner);
void add_spectrum_command(CLI::App& app, Runner& runner);
void add_freqresp_command(CLI::App& app, Runner& runner);

/// Applies "key=value" overrides to the plant; returns false (after printing why) on any error.
bool apply_plant_overrides(model::PlantParams& p, const std::vector<std::string>& sets);

/// Prints every validation error of `p` to stderr; returns true when `p` is valid.
bool report_invalid_plant(const model::PlantParams& p);

}  // namespace smc::app
