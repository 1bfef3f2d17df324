#include "app/scenario_args.h"

#include <iostream>

#include "model/scenario_io.h"

namespace smc::app {

void add_scenario_options(CLI::App* cmd, ScenarioArgs& a, bool positional) {
  const char* help = "Scenario JSON file, or 'paper' for the built-in paper scenario";
  if (positional)
    cmd->add_option("scenario", a.scenario, help)->capture_default_str();
  else
    cmd->add_option("--scenario", a.scenario, help)->capture_default_str();
  static const std::string controllers = [] {
    std::string names;
    for (const auto k : control::kAllControllerKinds)
      names += (names.empty() ? "" : ", ") + std::string(control::controller_name(k));
    return names;
  }();
  cmd->add_option("--controller", a.controller, controllers);
  cmd->add_option("--condition", a.condition,
                  "Load condition: nominal, inertia, dcload or profile (its preset)");
  cmd->add_option("--set", a.sets,
                  "Override a parameter, group.key=value or a unique key (repeatable), e.g. gains.hosm_W=9, "
                  "load.T0_N_m=14.96, plant.R_c_Ohm=inf");
}

std::optional<model::Scenario> resolve_scenario(const ScenarioArgs& a) {
  model::Scenario s;
  if (a.scenario == "paper") {
    s = model::paper_scenario();
  } else {
    auto r = model::load_scenario_file(a.scenario);
    if (auto* e = std::get_if<std::string>(&r)) {
      std::cerr << "error: " << *e << "\n";
      return std::nullopt;
    }
    s = std::get<model::Scenario>(std::move(r));
  }
  std::vector<std::string> sets;
  if (!a.controller.empty()) sets.push_back("controller=" + a.controller);
  if (!a.condition.empty()) sets.push_back("load.condition=" + a.condition);
  sets.insert(sets.end(), a.sets.begin(), a.sets.end());
  for (const auto& kv : sets) {
    if (auto err = model::apply_scenario_override(s, kv)) {
      std::cerr << "error: " << *err << "\n";
      return std::nullopt;
    }
  }
  return s;
}

}  // namespace smc::app
