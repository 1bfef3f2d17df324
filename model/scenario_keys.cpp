#include "model/scenario_keys.h"

#include "io/file.h"
#include "model/param_table.h"

namespace smc::model {

namespace {

// Calls f(table, group struct) for the group of `g` in `s` (const or not).
template <class S, class F>
decltype(auto) with_group(S& s, ScenarioGroup g, F&& f) {
  switch (g) {
    case ScenarioGroup::plant:
      return f(plant_param_table(), s.plant);
    case ScenarioGroup::inverter:
      return f(inverter_param_table(), s.inverter);
    case ScenarioGroup::sensors:
      return f(sensor_param_table(), s.sensors);
    case ScenarioGroup::load:
      return f(load_param_table(), s.load);
    case ScenarioGroup::drive:
      return f(control::drive_param_table(), s.drive);
    case ScenarioGroup::gains:
      return f(control::controller_gain_table(), s.gains);
    case ScenarioGroup::reference:
      return f(control::reference_param_table(), s.reference);
    case ScenarioGroup::sim:
      break;
  }
  return f(sim_param_table(), s.sim);
}

}  // namespace

std::string ScenarioKey::path() const {
  return std::string(kScenarioGroupNames[static_cast<std::size_t>(group)]) + "." + spec->key;
}

std::variant<ScenarioKey, std::string> resolve_scenario_key(std::string_view path) {
  const auto dot = path.find('.');
  std::string groups;
  for (const char* g : kScenarioGroupNames) groups += (groups.empty() ? "" : ", ") + std::string(g);
  if (dot == std::string_view::npos)
    return io::quoted(std::string(path)) + " is not group.key (groups: " + groups + ")";
  const std::string_view group = path.substr(0, dot), key = path.substr(dot + 1);
  for (std::size_t gi = 0; gi < kScenarioGroupCount; ++gi) {
    if (group != kScenarioGroupNames[gi]) continue;
    const Scenario probe;
    return with_group(probe, static_cast<ScenarioGroup>(gi),
                      [&](auto table, const auto&) -> std::variant<ScenarioKey, std::string> {
                        std::string keys;
                        for (std::size_t r = 0; r < table.size(); ++r) {
                          if (key == table[r].spec.key || key == table[r].spec.symbol)
                            return ScenarioKey{static_cast<ScenarioGroup>(gi), r, &table[r].spec};
                          keys += (keys.empty() ? "" : ", ") + std::string(table[r].spec.key);
                        }
                        return "unknown key " + std::string(path) + " (" + std::string(group) +
                               " keys: " + keys + ")";
                      });
  }
  return "unknown group '" + std::string(group) + "' in " + std::string(path) + " (groups: " + groups + ")";
}

std::vector<ScenarioKey> all_scenario_keys() {
  std::vector<ScenarioKey> keys;
  const Scenario probe;
  for (std::size_t gi = 0; gi < kScenarioGroupCount; ++gi)
    with_group(probe, static_cast<ScenarioGroup>(gi), [&](auto table, const auto&) {
      for (std::size_t r = 0; r < table.size(); ++r)
        keys.push_back(ScenarioKey{static_cast<ScenarioGroup>(gi), r, &table[r].spec});
    });
  return keys;
}

double get_scenario_value(const Scenario& s, const ScenarioKey& key) {
  return with_group(s, key.group, [&](auto table, const auto& g) {
    return static_cast<double>(g.*(table[key.row].field));
  });
}

std::optional<std::string> set_scenario_value(Scenario& s, const ScenarioKey& key, double value) {
  const auto check = control::check_param(*key.spec, value);
  if (check != control::ParamCheck::ok)
    return std::string(kScenarioGroupNames[static_cast<std::size_t>(key.group)]) + "." +
           param_error_message(*key.spec, value, check);
  if (key.is_load_condition()) {
    s.load = load_preset(control::param_enum(value, LoadCondition::nominal));
    return std::nullopt;
  }
  with_group(s, key.group, [&](auto table, auto& g) {
    using V = std::remove_reference_t<decltype(g.*(table[key.row].field))>;
    g.*(table[key.row].field) = static_cast<V>(value);
  });
  return std::nullopt;
}

}  // namespace smc::model
