// `smc-sim params`: the plant parameter table (key, symbol, default, range, unit, help), and the
// shared --set handling.
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "model/plant_sim.h"
#include "model/scenario_schema.h"
#include "model/sweep_spec.h"
#include "model/tune_spec.h"

namespace smc::app {

bool apply_plant_overrides(model::PlantParams& p, const std::vector<std::string>& sets) {
  for (const auto& kv : sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      std::cerr << "error: --set expects key=value, got '" << kv << "'\n";
      return false;
    }
    const std::string key = kv.substr(0, eq);
    const std::string text = kv.substr(eq + 1);
    errno = 0;
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end == nullptr || *end != '\0' || errno == ERANGE) {
      std::cerr << "error: --set " << key << ": '" << text << "' is not a number\n";
      return false;
    }
    if (auto err = model::set_param(model::plant_param_table(), p, key, value)) {
      std::cerr << "error: " << *err << "\n";
      if (err->rfind("unknown parameter", 0) == 0) std::cerr << "       (smc-sim params lists them)\n";
      return false;
    }
  }
  return true;
}

bool report_invalid_plant(const model::PlantParams& p) {
  const auto errors = model::validate_plant(p);
  for (const auto& e : errors) std::cerr << "error: " << e << "\n";
  return errors.empty();
}

void add_schema_command(CLI::App& app, Runner& runner) {
  auto* cmd = app.add_subcommand(
      "schema",
      "Print the JSON Schema of scenario documents, or with --sweep / --tune of sweep or tuning specs (from "
      "the tables)");
  auto sweep = std::make_shared<bool>(false), tune = std::make_shared<bool>(false);
  auto* sweep_flag = cmd->add_flag("--sweep", *sweep, "The schema of sweep specs (smc-sim sweep) instead");
  cmd->add_flag("--tune", *tune, "The schema of tuning specs (smc-sim tune) instead")->excludes(sweep_flag);
  cmd->callback([&runner, sweep, tune] {
    runner = [sweep, tune] {
      const std::string schema = *sweep  ? model::sweep_json_schema()
                                 : *tune ? model::tune_spec_json_schema()
                                         : model::scenario_json_schema();
      std::fputs(schema.c_str(), stdout);
      return 0;
    };
  });
}

void add_params_command(CLI::App& app, Runner& runner) {
  auto* cmd =
      app.add_subcommand("params", "List the plant parameters: key, symbol, default, allowed range, help");
  cmd->callback([&runner] {
    runner = [] {
      std::printf("%-22s %-12s %-10s %-34s %s\n", "key", "symbol", "default", "range", "help");
      for (const auto& row : model::plant_param_table()) {
        char range[96];
        control::format_range(row.spec, range, sizeof range);
        std::printf("%-22s %-12s %-10g %-34s %s\n", row.spec.key, row.spec.symbol, row.spec.default_value,
                    range, row.spec.help);
      }
      return 0;
    };
  });
}

}  // namespace smc::app
