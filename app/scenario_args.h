#pragma once
// Shared handling of a scenario argument on the command line: a file, or the built-in "paper";
// then --controller, --condition and --set overrides, validated. Errors print and return nullopt.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "model/scenario.h"

namespace smc::app {

struct ScenarioArgs {
  std::string scenario = "paper";
  std::string controller;
  std::string condition;
  std::vector<std::string> sets;
};

void add_scenario_options(CLI::App* cmd, ScenarioArgs& a, bool positional = true);

std::optional<model::Scenario> resolve_scenario(const ScenarioArgs& a);

}  // namespace smc::app
