#include "model/scenario_schema.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "control/controller_params.h"
#include "model/scenario.h"
#include "model/scenario_io.h"
#include "model/scenario_schema.h"

namespace smc::model {

using nlohmann::json;

json param_json_schema(const control::ParamSpec& p) {
  json n = {{"type", p.integer ? "integer" : "number"}};
  n[p.min_inclusive ? "minimum" : "exclusiveMinimum"] = p.min_value;
  if (std::isfinite(p.max_value)) n[p.max_inclusive ? "maximum" : "exclusiveMaximum"] = p.max_value;
  json any = json::array({n});
  if (std::isinf(p.max_value) && p.max_inclusive) any.push_back({{"const", "inf"}});
  if (p.names != nullptr) {  // an enumeration: its names, or (older files) the number
    json names = json::array();
    for (std::size_t i = 0; i < p.names->count; ++i) names.push_back(p.names->names[i]);
    any.insert(any.begin(), json{{"enum", names}});
  }
  json row = any.size() == 1 ? n : json{{"anyOf", any}};
  row["description"] = std::string(p.symbol) + " [" + p.unit + "]: " + p.help;
  row["default"] = p.default_value;
  return row;
}

namespace {

template <typename S, typename V>
json group_schema(std::span<const FieldSpec<S, V>> table) {
  json props = json::object();
  for (const auto& row : table) props[row.spec.key] = param_json_schema(row.spec);
  return {{"type", "object"}, {"additionalProperties", false}, {"properties", props}};
}
}  // namespace

std::string scenario_json_schema() {
  json controllers = json::array();
  for (auto k : control::kAllControllerKinds) controllers.push_back(control::controller_name(k));
  json props = {
      {"format", {{"const", "smc-workbench-scenario"}}},
      {"version", {{"type", "integer"}, {"minimum", 1}, {"maximum", kScenarioFormatVersion}}},
      {"name", {{"type", "string"}}},
      {"description", {{"type", "string"}}},
      {"controller", {{"enum", controllers}}},
      {"plant", group_schema(plant_param_table())},
      {"inverter", group_schema(inverter_param_table())},
      {"sensors", group_schema(sensor_param_table())},
      {"load", group_schema(load_param_table())},
      {"drive", group_schema(control::drive_param_table())},
      {"gains", group_schema(control::controller_gain_table())},
      {"reference", group_schema(control::reference_param_table())},
      {"sim", group_schema(sim_param_table())},
      {"ident", group_schema(control::ident_param_table())},
      {"excite", group_schema(control::excite_param_table())},
      {"load_profile",
       {{"type", "array"},
        {"items", {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 2}, {"maxItems", 2}}}}},
      {"reference_table",
       {{"type", "array"},
        {"items", {{"type", "array"}, {"items", {{"type", "number"}}}, {"minItems", 2}, {"maxItems", 4}}}}},
  };
  return object_schema_text(
      "SMC Workbench scenario (format version " + std::to_string(kScenarioFormatVersion) + ")", props);
}

std::string object_schema_text(const std::string& title, const json& properties) {
  const json schema = {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
                       {"title", title},
                       {"type", "object"},
                       {"required", {"format", "version"}},
                       {"additionalProperties", false},
                       {"properties", properties}};
  return schema.dump(2) + "\n";
}

}  // namespace smc::model
