// libFuzzer target of the scenario reader (model/scenario_io.h). An input starting with '{', '[' or
// a blank is a scenario document; anything else is a --set assignment applied to the paper scenario.
// Checked (trapping on failure, under ASan/UBSan): nothing throws; an accepted document validates,
// and writing it and reading it back gives the same document (the writer's output is always
// readable, and every value survives).
#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>

#include "model/scenario_io.h"

using namespace smc::model;

namespace {

void check(bool ok) {
  if (!ok) __builtin_trap();
}

void check_round_trip(const Scenario& s) {
  check(validate_scenario(s).empty());
  const std::string text = scenario_to_json(s);
  const auto again = scenario_from_json(text);
  check(std::holds_alternative<Scenario>(again));
  check(scenario_to_json(std::get<Scenario>(again)) == text);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const char first = text.empty() ? '{' : text.front();
  if (first == '{' || first == '[' || first == ' ' || first == '\n' || first == '\t') {
    const auto r = scenario_from_json(text);
    if (const auto* s = std::get_if<Scenario>(&r)) check_round_trip(*s);
    return 0;
  }
  Scenario s = paper_scenario();
  if (!apply_scenario_override(s, text)) check_round_trip(s);
  return 0;
}
