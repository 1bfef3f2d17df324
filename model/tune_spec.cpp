#include "model/tune_spec.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "model/json_check.h"
#include "model/metrics.h"
#include "model/scenario_io.h"
#include "model/scenario_schema.h"
#include "model/sweep.h"

namespace smc::model {

using nlohmann::json;

namespace {

constexpr const char* kFormat = "smc-workbench-tune";

#define SMC_TUNE_COST_ROW(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) \
  {SMC_PARAM_SPEC(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help), &TuneCostParams::name},
#define SMC_TUNE_ROBUST_ROW(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) \
  {SMC_PARAM_SPEC(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help), &TuneRobustParams::name},
#define SMC_TUNE_OPTIMIZER_ROW(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) \
  {SMC_PARAM_SPEC(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help), &TuneOptimizerParams::name},
const FieldSpec<TuneCostParams> kCostTable[] = {SMC_TUNE_COST_PARAMS(SMC_TUNE_COST_ROW)};
const FieldSpec<TuneRobustParams> kRobustTable[] = {SMC_TUNE_ROBUST_PARAMS(SMC_TUNE_ROBUST_ROW)};
const FieldSpec<TuneOptimizerParams> kOptimizerTable[] = {SMC_TUNE_OPTIMIZER_PARAMS(SMC_TUNE_OPTIMIZER_ROW)};

// "a, b or c"
std::string list_text(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out;
}

// The scalar options of one group from its table; `extra` keys are the caller's (arrays, objects).
template <typename S>
std::optional<std::string> read_group(const char* group, std::span<const FieldSpec<S>> table, const json& g,
                                      S& s, const std::vector<std::string>& extra = {}) {
  if (!g.is_object()) return std::string(group) + " must be an object";
  for (const auto& [key, value] : g.items()) {
    if (std::find(extra.begin(), extra.end(), key) != extra.end()) continue;
    const auto* row = find_param(table, key);
    if (row == nullptr || key != row->spec.key) {
      std::vector<std::string> keys(extra);
      for (const auto& r : table) keys.push_back(r.spec.key);
      return "unknown key " + std::string(group) + "." + key + " (allowed: " + list_text(keys) + ")";
    }
    const auto num = param_value_from_json(row->spec, value, std::string(group) + "." + key);
    if (const auto* e = std::get_if<std::string>(&num)) return *e;
    if (auto err = set_param(table, s, key, std::get<double>(num))) return std::string(group) + "." + *err;
  }
  return std::nullopt;
}

std::vector<std::string> metric_keys() {
  std::vector<std::string> keys;
  for (const auto& f : kMetricFields) keys.push_back(f.key);
  return keys;
}

std::optional<std::string> read_terms(const json& terms, std::vector<CostTerm>& out) {
  if (!terms.is_array() || terms.empty())
    return std::string("cost.terms must be a non-empty array of {\"metric\": NAME, \"weight\": w}");
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const std::string at = "cost.terms[" + std::to_string(i) + "]";
    const json& t = terms[i];
    if (!t.is_object()) return at + " must be an object {\"metric\": NAME, \"weight\": w}";
    CostTerm term;
    bool have_metric = false, have_weight = false;
    for (const auto& [key, value] : t.items()) {
      if (key == "metric") {
        const auto names = metric_keys();
        const auto it =
            value.is_string() ? std::find(names.begin(), names.end(), value.get<std::string>()) : names.end();
        if (it == names.end()) return at + ".metric must be one of " + list_text(names);
        term.metric = static_cast<std::size_t>(it - names.begin());
        have_metric = true;
      } else if (key == "weight") {
        if (!value.is_number() || !std::isfinite(value.get<double>()) || value.get<double>() < 0)
          return at + ".weight must be a finite number >= 0";
        term.weight = value.get<double>();
        have_weight = true;
      } else {
        return "unknown key " + at + "." + key + " (allowed: metric, weight)";
      }
    }
    if (!have_metric) return at + ": \"metric\" is missing";
    if (!have_weight) return at + ": \"weight\" is missing";
    out.push_back(term);
  }
  return std::nullopt;
}

std::optional<std::string> read_gains(const json& gains, control::ControllerKind controller,
                                      const control::ControllerGains& base, std::vector<TuneGain>& out) {
  if (!gains.is_array() || gains.empty())
    return std::string("gains must be a non-empty array of {\"key\", \"min\", \"max\", \"scale\"}");
  const auto table = control::controller_gain_table();
  for (std::size_t i = 0; i < gains.size(); ++i) {
    const std::string at = "gains[" + std::to_string(i) + "]";
    const json& g = gains[i];
    if (!g.is_object()) return at + " must be an object {\"key\", \"min\", \"max\", \"scale\"}";
    TuneGain tg;
    const FieldSpec<control::ControllerGains, control::real_t>* row = nullptr;
    bool have_min = false, have_max = false, have_start = false;
    for (const auto& [key, value] : g.items()) {
      if (key == "key") {
        std::vector<std::string> names;
        for (std::size_t r = 0; r < table.size(); ++r) {
          if (!control::controller_uses_gain(controller, r) || table[r].spec.names != nullptr ||
              table[r].spec.integer)
            continue;
          names.push_back(table[r].spec.key);
          if (value.is_string() && value.get<std::string>() == table[r].spec.key) {
            row = &table[r];
            tg.row = r;
          }
        }
        if (row == nullptr)
          return at + ".key must be a continuous gain of controller " + control::controller_name(controller) +
                 ": " + list_text(names);
      } else if (key == "min" || key == "max" || key == "start") {
        if (!value.is_number() || !std::isfinite(value.get<double>()))
          return at + "." + key + " must be a finite number";
        (key == "min" ? tg.min : key == "max" ? tg.max : tg.start) = value.get<double>();
        (key == "min" ? have_min : key == "max" ? have_max : have_start) = true;
      } else if (key == "scale") {
        if (!value.is_string() || (value != "log" && value != "linear"))
          return at + ".scale must be \"log\" or \"linear\"";
        tg.log = value == "log";
      } else {
        return "unknown key " + at + "." + key + " (allowed: key, min, max, scale, start)";
      }
    }
    if (row == nullptr) return at + ": \"key\" is missing";
    if (!have_min || !have_max) return at + " (" + row->spec.key + "): \"min\" and \"max\" are required";
    for (const auto& [name, v] : {std::pair{"min", tg.min}, std::pair{"max", tg.max}}) {
      const auto check = control::check_param(row->spec, v);
      if (check != control::ParamCheck::ok)
        return at + "." + name + ": " + param_error_message(row->spec, v, check);
    }
    if (!(tg.min < tg.max)) return at + " (" + row->spec.key + "): min must be below max";
    if (tg.log && !(tg.min > 0)) return at + ".min must be above 0 for \"scale\": \"log\"";
    if (have_start && (tg.start < tg.min || tg.start > tg.max)) return at + ".start must lie in [min, max]";
    if (!have_start) tg.start = std::clamp(static_cast<double>(base.*(row->field)), tg.min, tg.max);
    for (const auto& other : out)
      if (other.row == tg.row) return at + ".key: " + row->spec.key + " is listed twice";
    out.push_back(tg);
  }
  return std::nullopt;
}

std::variant<Scenario, std::string> read_base(const json& doc, const std::string& base_dir, TuneSpec& spec) {
  if (!doc.contains("scenario"))
    return std::string("\"scenario\" is missing (\"paper\", a file or a document)");
  const json& sc = doc["scenario"];
  std::variant<Scenario, std::string> r;
  if (sc.is_string() && sc == "paper") {
    spec.scenario_source = "paper";
    r = paper_scenario();
  } else if (sc.is_string()) {
    spec.scenario_source = sc.get<std::string>();
    std::filesystem::path p(spec.scenario_source);
    if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
    r = load_scenario_file(p.string());
  } else if (sc.is_object()) {
    spec.scenario_source = "inline";
    r = scenario_from_json_value(sc);
  } else {
    return std::string("scenario must be \"paper\", a file name or a scenario document");
  }
  if (auto* e = std::get_if<std::string>(&r)) return "scenario: " + *e;
  Scenario s = std::get<Scenario>(std::move(r));
  if (doc.contains("set")) {
    const json& sets = doc["set"];
    if (!sets.is_array()) return std::string("set must be an array of \"group.key=value\" strings");
    for (std::size_t i = 0; i < sets.size(); ++i) {
      if (!sets[i].is_string()) return "set[" + std::to_string(i) + "] must be a string \"group.key=value\"";
      spec.sets.push_back(sets[i].get<std::string>());
      if (auto e = apply_scenario_override(s, spec.sets.back()))
        return "set[" + std::to_string(i) + "]: " + *e;
    }
  }
  if (doc.contains("controller")) {
    const json& c = doc["controller"];
    if (!c.is_string() || !control::parse_controller(c.get<std::string>().c_str(), s.controller)) {
      std::vector<std::string> names;
      for (const auto k : control::kAllControllerKinds) names.push_back(control::controller_name(k));
      return "controller must be one of " + list_text(names);
    }
  }
  return s;
}

// The robust group's axes as a sweep spec over the tuning's base scenario (the sweep's reader checks
// them and freezes the estimates); every draw the tuning will use is built once here, so that a draw
// out of its parameter's range is refused now, not in the middle of a tuning.
std::optional<std::string> read_uncertainty(const json& robust, const std::string& base_dir, TuneSpec& spec) {
  const auto draws = static_cast<std::size_t>(spec.robust.draws);
  const auto held_out = static_cast<std::size_t>(spec.robust.held_out);
  if (!robust.contains("axes")) {
    if (draws > 0 || held_out > 0)
      return std::string(
          "robust.axes is missing: robust.draws and robust.held_out need the plant's uncertainty");
    return std::nullopt;
  }
  if (draws == 0 && held_out == 0)
    return std::string("robust.axes is given, but robust.draws and held_out are 0");
  const json& axes = robust["axes"];
  if (!axes.is_array() || axes.empty())
    return std::string("robust.axes must be a non-empty array of sweep axes");
  json sweep = {{"format", kSweepFormat},
                {"version", kSweepFormatVersion},
                {"base", scenario_to_json_value(spec.base)},
                {"controllers", json::array({control::controller_name(spec.base.controller)})},
                {"axes", axes},
                {"points", std::max<std::size_t>(1, draws)},
                {"seed", spec.seed}};
  if (robust.contains("estimates")) sweep["estimates"] = robust["estimates"];
  auto r = sweep_spec_from_json_value(sweep, base_dir);
  if (auto* e = std::get_if<std::string>(&r)) return "robust: " + *e;
  auto u = std::get<SweepSpec>(std::move(r));
  for (std::size_t i = 0; i < u.axes.size(); ++i)
    if (u.axes[i].is_grid())
      return "robust.axes[" + std::to_string(i) +
             "].kind must be a random kind (uniform, log_uniform, lhs, normal, "
             "truncated_normal): the robust cost is over random plant draws";
  const auto all = draw_scenarios(u, u.base, 0, draws + held_out);
  if (const auto* e = std::get_if<std::string>(&all)) return "robust: " + *e;
  spec.uncertainty = std::move(u);
  return std::nullopt;
}

std::variant<TuneSpec, std::string> from_doc(const json& doc, const std::string& base_dir) {
  if (!doc.is_object()) return std::string("a tuning spec must be a JSON object");
  if (!doc.contains("format") || doc["format"] != kFormat)
    return std::string("not a tuning spec (\"format\" must be \"") + kFormat + "\")";
  const json& v = doc.contains("version") ? doc["version"] : json();
  if (!v.is_number_integer() || v.get<std::int64_t>() < 1)
    return "\"version\" must be an integer (1 to " + std::to_string(kTuneFormatVersion) + ")";
  if (v.is_number_unsigned() ? v.get<std::uint64_t>() > kTuneFormatVersion
                             : v.get<std::int64_t>() > kTuneFormatVersion)
    return "tuning spec version " + v.dump() + " is newer than this program understands (1 to " +
           std::to_string(kTuneFormatVersion) + "); update SMC Workbench";

  TuneSpec spec;
  static const std::vector<std::string> kTop = {"format",   "version", "name",       "description",
                                                "scenario", "set",     "controller", "gains",
                                                "cost",     "robust",  "optimizer",  "seed"};
  for (const auto& [key, value] : doc.items())
    if (std::find(kTop.begin(), kTop.end(), key) == kTop.end())
      return "unknown key " + key + " (allowed: " + list_text(kTop) + ")";
  for (const char* key : {"name", "description"}) {
    if (!doc.contains(key)) continue;
    if (!doc[key].is_string()) return std::string(key) + " must be a string";
    const auto& text = doc[key].get_ref<const std::string&>();
    const std::size_t max = std::string_view(key) == "name" ? kMaxNameChars : kMaxDescriptionChars;
    if (text.size() > max) return std::string(key) + " is longer than " + std::to_string(max) + " bytes";
    (std::string_view(key) == "name" ? spec.name : spec.description) = text;
  }
  auto base = read_base(doc, base_dir, spec);
  if (auto* e = std::get_if<std::string>(&base)) return *e;
  spec.base = std::get<Scenario>(std::move(base));
  if (spec.name.empty()) spec.name = spec.base.name;
  const auto problems = validate_scenario(spec.base);
  if (!problems.empty()) return "scenario (after set and controller): " + problems.front();

  if (!doc.contains("gains")) return std::string("\"gains\" is missing (the gains to tune, with bounds)");
  if (auto e = read_gains(doc["gains"], spec.base.controller, spec.base.gains, spec.gains)) return *e;
  if (!doc.contains("cost")) return std::string("\"cost\" is missing (its \"terms\" at least)");
  if (auto e = read_group("cost", tune_cost_param_table(), doc["cost"], spec.cost, {"terms"})) return *e;
  if (!doc["cost"].contains("terms")) return std::string("cost.terms is missing");
  if (auto e = read_terms(doc["cost"]["terms"], spec.terms)) return *e;
  if (doc.contains("robust")) {
    if (auto e = read_group("robust", tune_robust_param_table(), doc["robust"], spec.robust,
                            {"axes", "estimates"}))
      return *e;
    if (auto e = read_uncertainty(doc["robust"], base_dir, spec)) return *e;
  }
  if (doc.contains("optimizer"))
    if (auto e = read_group("optimizer", tune_optimizer_param_table(), doc["optimizer"], spec.optimizer))
      return *e;
  if (doc.contains("seed")) {
    const json& s = doc["seed"];
    if (!s.is_number_unsigned() && !(s.is_number_integer() && s.get<std::int64_t>() >= 0))
      return std::string("seed must be a whole number >= 0");
    spec.seed = s.get<std::uint64_t>();
  }
  spec.document = doc.dump(2);
  return spec;
}

}  // namespace

std::span<const FieldSpec<TuneCostParams>> tune_cost_param_table() {
  return kCostTable;
}
std::span<const FieldSpec<TuneRobustParams>> tune_robust_param_table() {
  return kRobustTable;
}
std::span<const FieldSpec<TuneOptimizerParams>> tune_optimizer_param_table() {
  return kOptimizerTable;
}

const char* TuneGain::key() const {
  return control::controller_gain_table()[row].spec.key;
}

double gain_at(const TuneGain& g, double u) {
  u = std::clamp(u, 0.0, 1.0);
  const double v = g.log ? g.min * std::pow(g.max / g.min, u) : g.min + u * (g.max - g.min);
  return std::clamp(v, g.min, g.max);  // pow's rounding must not leave the bounds
}

double gain_coordinate(const TuneGain& g, double value) {
  const double u =
      g.log ? std::log(value / g.min) / std::log(g.max / g.min) : (value - g.min) / (g.max - g.min);
  return std::clamp(u, 0.0, 1.0);
}

std::variant<TuneSpec, std::string> tune_spec_from_json(std::string_view text, const std::string& base_dir) {
  if (text.size() > kMaxScenarioFileBytes) return std::string("the tuning spec is too large");
  if (auto e = check_json_text(text)) return *e;
  try {
    return from_doc(json::parse(text), base_dir);
  } catch (const std::exception& e) {  // every access is checked; a net so that no file aborts a run
    return std::string("cannot read the tuning spec (") + e.what() + ")";
  }
}

std::variant<TuneSpec, std::string> load_tune_spec_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return "'" + path + "' is a directory, not a tuning spec";
  if (const auto size = std::filesystem::file_size(path, ec); !ec && size > kMaxScenarioFileBytes)
    return "'" + path + "' is too large for a tuning spec";
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot open tuning spec '" + path + "'";
  std::ostringstream ss;
  ss << in.rdbuf();
  auto r = tune_spec_from_json(ss.str(), std::filesystem::path(path).parent_path().string());
  if (auto* e = std::get_if<std::string>(&r)) return path + ": " + *e;
  return r;
}

namespace {
template <typename S>
json group_schema(std::span<const FieldSpec<S>> table, json extra = json::object()) {
  for (const auto& row : table) extra[row.spec.key] = param_json_schema(row.spec);
  return {{"type", "object"}, {"additionalProperties", false}, {"properties", extra}};
}
}  // namespace

std::string tune_spec_json_schema() {
  json gain_keys = json::array();
  const auto table = control::controller_gain_table();
  for (const auto& row : table)
    if (row.spec.names == nullptr && !row.spec.integer) gain_keys.push_back(row.spec.key);
  json controllers = json::array();
  for (auto k : control::kAllControllerKinds) controllers.push_back(control::controller_name(k));
  json scenario = json::parse(scenario_json_schema());
  scenario.erase("$schema");
  const json gain = {
      {"type", "object"},
      {"additionalProperties", false},
      {"required", {"key", "min", "max"}},
      {"properties",
       {{"key", {{"enum", gain_keys}, {"description", "A gain of the controller (smc-sim schema: gains)"}}},
        {"min", {{"type", "number"}, {"description", "Lower bound, within the gain's own range"}}},
        {"max", {{"type", "number"}, {"description", "Upper bound, above min"}}},
        {"scale", {{"enum", {"log", "linear"}}, {"default", "linear"}}},
        {"start", {{"type", "number"}, {"description", "Start value; default: the scenario's, clipped"}}}}}};
  const json term = {
      {"type", "object"},
      {"additionalProperties", false},
      {"required", {"metric", "weight"}},
      {"properties",
       {{"metric", {{"enum", metric_keys()}, {"description", "A run metric (model/metrics.h)"}}},
        {"weight", {{"type", "number"}, {"minimum", 0}}}}}};
  json props = {
      {"format", {{"const", kFormat}}},
      {"version", {{"type", "integer"}, {"minimum", 1}, {"maximum", kTuneFormatVersion}}},
      {"name", {{"type", "string"}}},
      {"description", {{"type", "string"}}},
      {"scenario",
       {{"description", "\"paper\", a scenario file (relative to the spec's folder) or a scenario document"},
        {"anyOf", json::array({{{"type", "string"}}, {{"$ref", "#/$defs/scenario"}}})}}},
      {"set",
       {{"type", "array"}, {"items", {{"type", "string"}}}, {"description", "group.key=value overrides"}}},
      {"controller", {{"enum", controllers}}},
      {"gains", {{"type", "array"}, {"minItems", 1}, {"items", gain}}},
      {"cost", group_schema(tune_cost_param_table(),
                            {{"terms", {{"type", "array"}, {"minItems", 1}, {"items", term}}}})},
      {"robust",
       group_schema(
           tune_robust_param_table(),
           {{"axes",
             {{"type", "array"}, {"description", "Random axes of a sweep spec (smc-sim schema --sweep)"}}},
            {"estimates", {{"enum", {"nominal", "follow_plant"}}, {"default", "nominal"}}}})},
      {"optimizer", group_schema(tune_optimizer_param_table())},
      {"seed", {{"type", "integer"}, {"minimum", 0}, {"default", 1}}},
  };
  const json schema = {
      {"$schema", "https://json-schema.org/draft/2020-12/schema"},
      {"title", "SMC Workbench tuning spec (format version " + std::to_string(kTuneFormatVersion) + ")"},
      {"type", "object"},
      {"required", {"format", "version", "scenario", "gains", "cost"}},
      {"additionalProperties", false},
      {"properties", props},
      {"$defs", {{"scenario", scenario}}}};
  return schema.dump(2) + "\n";
}

}  // namespace smc::model
