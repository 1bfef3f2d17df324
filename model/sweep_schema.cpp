// The JSON Schema of sweep specs, from the same tables the reader uses (model/sweep_spec.h): the axis
// kinds and their fields, the controllers of the registry and every scenario parameter key.
#include <nlohmann/json.hpp>

#include "model/scenario_io.h"
#include "model/scenario_schema.h"
#include "model/sweep_spec.h"

namespace smc::model {

namespace {
using nlohmann::json;

json axis_schema(AxisKind kind, const json& keys) {
  const json number = {{"type", "number"}};
  json props = {
      {"key", {{"enum", keys}}},
      {"kind", {{"const", kAxisKindNames[static_cast<std::size_t>(kind)]}}},
      {"relative", {{"type", "boolean"}, {"description", "every number is a factor of the base value"}}}};
  json required = {"key", "kind"};
  const auto need = [&](std::initializer_list<const char*> fields, const json& schema) {
    for (const char* f : fields) {
      props[f] = schema;
      required.push_back(f);
    }
  };
  switch (kind) {
    case AxisKind::values:
      need({"values"}, {{"type", "array"},
                        {"minItems", 1},
                        {"maxItems", kMaxAxisValues},
                        {"items", {{"anyOf", json::array({number, {{"type", "string"}}})}}}});
      break;
    case AxisKind::linear:
    case AxisKind::log:
      need({"from", "to"}, number);
      need({"count"}, {{"type", "integer"}, {"minimum", 1}, {"maximum", kMaxAxisValues}});
      break;
    case AxisKind::normal:
      need({"mean"}, number);
      need({"sd"}, {{"type", "number"}, {"exclusiveMinimum", 0}});
      break;
    case AxisKind::truncated_normal:
      need({"mean", "min", "max"}, number);
      need({"sd"}, {{"type", "number"}, {"exclusiveMinimum", 0}});
      break;
    default:
      need({"min", "max"}, number);
      break;
  }
  return {{"type", "object"}, {"additionalProperties", false}, {"required", required}, {"properties", props}};
}
}  // namespace

std::string sweep_json_schema() {
  json keys = json::array();
  const json scenario = json::parse(scenario_json_schema());
  for (const char* g : kScenarioGroupNames)
    for (const auto& [key, row] : scenario["properties"][g]["properties"].items())
      keys.push_back(std::string(g) + "." + key);
  json controllers = json::array();
  for (auto k : control::kAllControllerKinds) controllers.push_back(control::controller_name(k));
  json kinds = json::array();
  for (std::size_t k = 0; k < std::size(kAxisKindNames); ++k)
    kinds.push_back(axis_schema(static_cast<AxisKind>(k), keys));
  json base_object = scenario;
  base_object.erase("$schema");
  base_object["required"] = json::array();
  const json props = {
      {"format", {{"const", kSweepFormat}}},
      {"version", {{"const", kSweepFormatVersion}}},
      {"name", {{"type", "string"}, {"maxLength", kMaxNameChars}}},
      {"description", {{"type", "string"}, {"maxLength", kMaxDescriptionChars}}},
      {"base",
       {{"description", "\"paper\", a scenario file (relative to the spec) or a scenario object"},
        {"anyOf", json::array({{{"type", "string"}}, base_object})}}},
      {"controllers",
       {{"type", "array"}, {"minItems", 1}, {"uniqueItems", true}, {"items", {{"enum", controllers}}}}},
      {"axes", {{"type", "array"}, {"maxItems", kMaxSweepAxes}, {"items", {{"oneOf", kinds}}}}},
      {"points",
       {{"type", "integer"},
        {"minimum", 1},
        {"maximum", kMaxSweepPoints},
        {"description", "random draws per grid point (needed with a random or lhs axis)"}}},
      {"seed", {{"type", "integer"}, {"minimum", 0}}},
      {"estimates", {{"enum", {"nominal", "follow_plant"}}}},
  };
  const json schema = {
      {"$schema", "https://json-schema.org/draft/2020-12/schema"},
      {"title", "SMC Workbench sweep spec (format version " + std::to_string(kSweepFormatVersion) + ")"},
      {"type", "object"},
      {"required", {"format", "version"}},
      {"additionalProperties", false},
      {"properties", props}};
  return schema.dump(2) + "\n";
}

}  // namespace smc::model
