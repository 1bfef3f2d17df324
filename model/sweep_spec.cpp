#include "model/sweep_spec.h"
#include "io/file.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "model/json_check.h"
#include "model/param_table.h"
#include "model/scenario_io.h"

namespace smc::model {

using nlohmann::json;

namespace {

const char* kind_name(AxisKind k) {
  return kAxisKindNames[static_cast<std::size_t>(k)];
}

std::string kind_list() {
  std::string s;
  for (const char* n : kAxisKindNames) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string fifteen_digits(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

// The fields each kind takes besides key, kind and relative.
std::vector<const char*> kind_fields(AxisKind k) {
  switch (k) {
    case AxisKind::values:
      return {"values"};
    case AxisKind::linear:
    case AxisKind::log:
      return {"from", "to", "count"};
    case AxisKind::uniform:
    case AxisKind::log_uniform:
    case AxisKind::lhs:
      return {"min", "max"};
    case AxisKind::normal:
      return {"mean", "sd"};
    case AxisKind::truncated_normal:
      break;
  }
  return {"mean", "sd", "min", "max"};
}

struct Reader {
  std::string error;
  bool fail(std::string e) {
    if (error.empty()) error = std::move(e);
    return false;
  }
};

bool read_number(Reader& r, const json& obj, const std::string& where, const char* field, double& out) {
  const auto it = obj.find(field);
  if (it == obj.end()) return r.fail(where + "." + field + " is missing");
  if (!it->is_number() || !std::isfinite(it->get<double>()))
    return r.fail(where + "." + field + " must be a finite number (got " + it->dump() + ")");
  out = it->get<double>();
  return true;
}

bool read_count(Reader& r, const json& v, const std::string& where, std::size_t max, std::size_t& out) {
  if (!v.is_number_integer() ||
      (v.is_number_integer() && !v.is_number_unsigned() && v.get<std::int64_t>() < 1))
    return r.fail(where + " must be an integer from 1 to " + std::to_string(max) + " (got " + v.dump() + ")");
  const auto n = v.get<std::uint64_t>();
  if (n < 1 || n > max)
    return r.fail(where + " must be an integer from 1 to " + std::to_string(max) + " (got " + v.dump() + ")");
  out = static_cast<std::size_t>(n);
  return true;
}

// A value of the axis against the parameter's range: "axes[0] (gains.hosm_rho): 1.5, the 3rd value, ..."
bool check_value(Reader& r, const SweepAxis& a, const std::string& where, const char* what, double v) {
  const auto check = control::check_param(*a.key.spec, v);
  if (check == control::ParamCheck::ok) return true;
  return r.fail(where + " (" + a.key.path() + "): " + what + " " + number_text(v) +
                (a.relative ? " (relative: times the base value " + number_text(a.base_value) + ")" : "") +
                " is not allowed: " + param_error_message(*a.key.spec, v, check));
}

bool read_axis(Reader& r, const json& j, std::size_t index, const Scenario& base, SweepAxis& a) {
  const std::string where = "axes[" + std::to_string(index) + "]";
  if (!j.is_object()) return r.fail(where + " must be an object with \"key\" and \"kind\"");
  if (!j.contains("key") || !j["key"].is_string())
    return r.fail(where + ".key must be a string \"group.key\", e.g. \"gains.hosm_W\"");
  auto key = resolve_scenario_key(j["key"].get<std::string>());
  if (auto* e = std::get_if<std::string>(&key)) return r.fail(where + ".key: " + *e);
  a.key = std::get<ScenarioKey>(key);
  const std::string here = where + " (" + a.key.path() + ")";
  if (!j.contains("kind") || !j["kind"].is_string())
    return r.fail(where + ".kind must be one of " + kind_list());
  const auto kind = j["kind"].get<std::string>();
  bool known = false;
  for (std::size_t k = 0; k < std::size(kAxisKindNames); ++k)
    if (kind == kAxisKindNames[k]) {
      a.kind = static_cast<AxisKind>(k);
      known = true;
    }
  if (!known) return r.fail(where + ".kind: unknown kind '" + kind + "' (" + kind_list() + ")");
  const auto fields = kind_fields(a.kind);
  for (const auto& [name, value] : j.items()) {
    bool ok = name == "key" || name == "kind" || name == "relative";
    for (const char* f : fields) ok = ok || name == f;
    if (!ok) {
      std::string allowed = "key, kind, relative";
      for (const char* f : fields) allowed += std::string(", ") + f;
      return r.fail(where + "." + name + ": not a field of a " + kind + " axis (allowed: " + allowed + ")");
    }
  }
  if (j.contains("relative")) {
    if (!j["relative"].is_boolean()) return r.fail(where + ".relative must be true or false");
    a.relative = j["relative"].get<bool>();
  }
  a.base_value = get_scenario_value(base, a.key);
  const double scale = a.relative ? a.base_value : 1.0;
  const bool integer = a.key.spec->integer;
  if (!a.is_grid() && integer)
    return r.fail(here + ": a " + kind + " axis draws continuous values; " + a.key.path() +
                  " takes whole numbers only (use a values, linear or log axis)");
  if (a.relative && a.key.spec->names != nullptr) return r.fail(here + ": an enumeration cannot be relative");

  switch (a.kind) {
    case AxisKind::values: {
      const json& v = j.contains("values") ? j["values"] : json();
      if (!v.is_array() || v.empty() || v.size() > kMaxAxisValues)
        return r.fail(where + ".values must be an array of 1 to " + std::to_string(kMaxAxisValues) +
                      " values");
      for (std::size_t i = 0; i < v.size(); ++i) {
        const std::string wi = where + ".values[" + std::to_string(i) + "]";
        double x = 0;
        if (v[i].is_string() && a.key.spec->names != nullptr) {
          if (!control::parse_param_name(*a.key.spec, v[i].get<std::string>().c_str(), x)) {
            std::string names;
            for (std::size_t n = 0; n < a.key.spec->names->count; ++n)
              names += (n ? ", " : "") + std::string(a.key.spec->names->names[n]);
            return r.fail(wi + ": unknown value " + v[i].dump() + " of " + a.key.path() + " (" + names + ")");
          }
        } else if (v[i].is_number() && std::isfinite(v[i].get<double>())) {
          x = v[i].get<double>() * scale;
        } else if (v[i] == "inf" && !a.relative) {
          x = INFINITY;
        } else {
          return r.fail(wi + " must be a number" + std::string(a.key.spec->names ? " or a name" : "") +
                        " (got " + v[i].dump() + ")");
        }
        if (!check_value(r, a, wi, "value", x)) return false;
        a.values.push_back(x);
        a.given.push_back(a.relative ? v[i].get<double>() : x);
      }
      a.count = a.values.size();
      return true;
    }
    case AxisKind::linear:
    case AxisKind::log: {
      if (!read_number(r, j, where, "from", a.from) || !read_number(r, j, where, "to", a.to)) return false;
      if (!j.contains("count")) return r.fail(where + ".count is missing");
      if (!read_count(r, j["count"], where + ".count", kMaxAxisValues, a.count)) return false;
      if (a.kind == AxisKind::log && !(a.from > 0 && a.to > 0))
        return r.fail(here + ": a log axis needs from > 0 and to > 0 (got from " + number_text(a.from) +
                      ", to " + number_text(a.to) + ")");
      const double n = static_cast<double>(a.count - 1);
      for (std::size_t i = 0; i < a.count; ++i) {
        const double f = a.count == 1 ? 0.0 : static_cast<double>(i) / n;
        double x = a.kind == AxisKind::linear
                       ? a.from + (a.to - a.from) * f
                       : std::exp(std::log(a.from) + (std::log(a.to) - std::log(a.from)) * f);
        // To 15 significant digits: 0.9, not 0.8999999999999999, in the file and on the command line.
        x = std::strtod(fifteen_digits(x).c_str(), nullptr);
        if (i == 0) x = a.from;
        if (i + 1 == a.count && a.count > 1) x = a.to;
        x *= scale;
        if (!check_value(r, a, where + " value " + std::to_string(i), "value", x)) return false;
        a.values.push_back(x);
      }
      return true;
    }
    case AxisKind::uniform:
    case AxisKind::log_uniform:
    case AxisKind::lhs:
    case AxisKind::truncated_normal: {
      if (a.kind == AxisKind::truncated_normal &&
          (!read_number(r, j, where, "mean", a.mean) || !read_number(r, j, where, "sd", a.sd)))
        return false;
      if (!read_number(r, j, where, "min", a.min) || !read_number(r, j, where, "max", a.max)) return false;
      if (!(a.min < a.max))
        return r.fail(here + ": min must be below max (got min " + number_text(a.min) + ", max " +
                      number_text(a.max) + ")");
      if (a.kind == AxisKind::log_uniform && !(a.min > 0))
        return r.fail(here + ": a log_uniform axis needs min > 0 (got " + number_text(a.min) + ")");
      if (a.kind == AxisKind::truncated_normal && !(a.sd > 0))
        return r.fail(here + ": sd must be above 0 (got " + number_text(a.sd) + ")");
      const double lo = std::min(a.min * scale, a.max * scale), hi = std::max(a.min * scale, a.max * scale);
      return check_value(r, a, where + ".min", "the bound", lo) &&
             check_value(r, a, where + ".max", "the bound", hi);
    }
    case AxisKind::normal:
      break;
  }
  if (!read_number(r, j, where, "mean", a.mean) || !read_number(r, j, where, "sd", a.sd)) return false;
  if (!(a.sd > 0)) return r.fail(here + ": sd must be above 0 (got " + number_text(a.sd) + ")");
  return true;
}

json axis_canonical(const SweepAxis& a) {
  json j = {{"key", a.key.path()}, {"kind", kind_name(a.kind)}, {"relative", a.relative}};
  switch (a.kind) {
    case AxisKind::values: {
      json v = json::array();
      for (const double x : a.given) {
        const char* name = control::param_value_name(*a.key.spec, x);
        if (name != nullptr)
          v.push_back(name);
        else if (std::isinf(x))
          v.push_back("inf");
        else
          v.push_back(x);
      }
      j["values"] = v;
      break;
    }
    case AxisKind::linear:
    case AxisKind::log:
      j.update({{"from", a.from}, {"to", a.to}, {"count", a.count}});
      break;
    case AxisKind::normal:
      j.update({{"mean", a.mean}, {"sd", a.sd}});
      break;
    case AxisKind::truncated_normal:
      j.update({{"mean", a.mean}, {"sd", a.sd}, {"min", a.min}, {"max", a.max}});
      break;
    default:
      j.update({{"min", a.min}, {"max", a.max}});
      break;
  }
  return j;
}

std::variant<Scenario, std::string> read_base(const json& b, const std::string& base_dir) {
  if (b.is_string()) {
    const auto& name = b.get_ref<const std::string&>();
    if (name == "paper") return paper_scenario();
    std::filesystem::path p(name);
    if (p.is_relative() && !base_dir.empty()) p = std::filesystem::path(base_dir) / p;
    auto s = load_scenario_file(p.lexically_normal().string());
    if (auto* e = std::get_if<std::string>(&s)) return "base: " + *e;
    return s;
  }
  if (b.is_object()) {
    json doc = b;
    if (!doc.contains("format")) doc["format"] = "smc-workbench-scenario";
    if (!doc.contains("version")) doc["version"] = kScenarioFormatVersion;
    auto s = scenario_from_json_value(doc);
    if (auto* e = std::get_if<std::string>(&s)) return "base: " + *e;
    return s;
  }
  return std::string(
      "base must be \"paper\", the path of a scenario file (relative to the spec) or a "
      "scenario object");
}

std::variant<SweepSpec, std::string> from_doc(const json& doc, const std::string& base_dir,
                                              const std::string& default_name) {
  if (!doc.is_object()) return std::string("a sweep spec must be a JSON object");
  if (!doc.contains("format") || doc["format"] != kSweepFormat)
    return std::string("not a sweep spec (\"format\" must be \"") + kSweepFormat + "\")";
  if (!doc.contains("version") || !doc["version"].is_number_integer())
    return std::string("\"version\" must be the integer ") + std::to_string(kSweepFormatVersion);
  if (doc["version"] != kSweepFormatVersion)
    return "sweep spec version " + doc["version"].dump() + " is not understood (this program reads version " +
           std::to_string(kSweepFormatVersion) + ")";
  static const std::set<std::string> kKeys = {"format",      "version", "name",   "description", "base",
                                              "controllers", "axes",    "points", "seed",        "estimates"};
  for (const auto& [key, value] : doc.items())
    if (!kKeys.count(key))
      return "unknown key " + key +
             " (allowed: format, version, name, description, base, controllers, axes, points, seed, "
             "estimates)";

  SweepSpec spec;
  spec.name = default_name;
  for (const char* k : {"name", "description"}) {
    if (!doc.contains(k)) continue;
    if (!doc[k].is_string()) return std::string(k) + " must be a string";
    const auto& t = doc[k].get_ref<const std::string&>();
    const std::size_t max = std::string_view(k) == "name" ? kMaxNameChars : kMaxDescriptionChars;
    if (t.size() > max) return std::string(k) + " is longer than " + std::to_string(max) + " bytes";
    (std::string_view(k) == "name" ? spec.name : spec.description) = t;
  }
  auto base = read_base(doc.contains("base") ? doc["base"] : json("paper"), base_dir);
  if (auto* e = std::get_if<std::string>(&base)) return *e;
  spec.base_as_given = std::get<Scenario>(std::move(base));

  if (doc.contains("controllers")) {
    const json& c = doc["controllers"];
    std::string names;
    for (const auto k : control::kAllControllerKinds)
      names += (names.empty() ? "" : ", ") + std::string(control::controller_name(k));
    if (!c.is_array() || c.empty()) return "controllers must be a non-empty array of names (" + names + ")";
    for (std::size_t i = 0; i < c.size(); ++i) {
      control::ControllerKind k{};
      if (!c[i].is_string() || !control::parse_controller(c[i].get<std::string>().c_str(), k))
        return "controllers[" + std::to_string(i) + "]: unknown controller " + c[i].dump() + " (" + names +
               ")";
      for (const auto seen : spec.controllers)
        if (seen == k) return "controllers[" + std::to_string(i) + "]: " + c[i].dump() + " is listed twice";
      spec.controllers.push_back(k);
    }
  } else {
    spec.controllers.push_back(spec.base_as_given.controller);
  }

  if (doc.contains("estimates")) {
    const json& e = doc["estimates"];
    if (e != "nominal" && e != "follow_plant")
      return "estimates must be \"nominal\" (the drive keeps the base's estimates while the plant is drawn) "
             "or \"follow_plant\" (got " +
             e.dump() + ")";
    spec.estimates_nominal = e == "nominal";
  }

  Reader r;
  if (doc.contains("axes")) {
    const json& axes = doc["axes"];
    if (!axes.is_array() || axes.size() > kMaxSweepAxes)
      return "axes must be an array of at most " + std::to_string(kMaxSweepAxes) + " axes";
    for (std::size_t i = 0; i < axes.size(); ++i) {
      SweepAxis a;
      if (!read_axis(r, axes[i], i, spec.base_as_given, a)) return r.error;
      for (std::size_t k = 0; k < spec.axes.size(); ++k)
        if (spec.axes[k].key.group == a.key.group && spec.axes[k].key.row == a.key.row)
          return "axes[" + std::to_string(i) + "].key: " + a.key.path() + " is already axes[" +
                 std::to_string(k) + "]";
      spec.axes.push_back(std::move(a));
    }
  }
  const bool random = spec.has_random_axes();
  if (doc.contains("points")) {
    if (!random) return std::string("points is the number of random draws: it needs a random or lhs axis");
    if (!read_count(r, doc["points"], "points", kMaxSweepPoints, spec.draws)) return r.error;
  } else if (random) {
    return std::string("points is missing: a spec with random or lhs axes needs the number of draws");
  }
  if (doc.contains("seed")) {
    const json& s = doc["seed"];
    if (!s.is_number_unsigned() && !(s.is_number_integer() && s.get<std::int64_t>() >= 0))
      return "seed must be an integer from 0 to 18446744073709551615 (got " + s.dump() + ")";
    spec.seed = s.get<std::uint64_t>();
  }
  // The product, checked step by step against the limit (no overflow).
  std::size_t total = spec.controllers.size();
  for (const auto& a : spec.axes)
    if (a.is_grid())
      total = a.values.size() > kMaxSweepPoints / total ? kMaxSweepPoints + 1 : total * a.values.size();
  total = spec.draws > kMaxSweepPoints / total ? kMaxSweepPoints + 1 : total * spec.draws;
  if (total > kMaxSweepPoints)
    return "the sweep has more than " + std::to_string(kMaxSweepPoints) +
           " points (controllers x grid values x points); split it";

  spec.base = spec.base_as_given;
  bool plant_axis = false;
  for (const auto& a : spec.axes) plant_axis = plant_axis || a.key.group == ScenarioGroup::plant;
  if (spec.estimates_nominal && plant_axis) {
    spec.base.drive = effective_drive(spec.base);
    spec.base.sim.estimates_follow_plant = 0.0;
    spec.estimates_frozen = true;
    const auto problems = validate_scenario(spec.base);
    if (!problems.empty()) return "base: with the estimates frozen at the base's plant: " + problems.front();
  }
  return spec;
}

}  // namespace

std::size_t SweepSpec::grid_size() const {
  std::size_t n = 1;
  for (const auto& a : axes)
    if (a.is_grid()) n *= a.values.size();
  return n;
}

std::size_t SweepSpec::point_count() const {
  return controllers.size() * grid_size() * draws;
}

bool SweepSpec::has_random_axes() const {
  for (const auto& a : axes)
    if (!a.is_grid()) return true;
  return false;
}

std::variant<SweepSpec, std::string> sweep_spec_from_json_value(const json& doc, const std::string& base_dir,
                                                                const std::string& default_name) {
  try {
    return from_doc(doc, base_dir, default_name);
  } catch (const std::exception& e) {  // every access is checked; a net so that no spec aborts a program
    return std::string("cannot read the sweep spec (") + e.what() + ")";
  }
}

std::variant<SweepSpec, std::string> sweep_spec_from_json(std::string_view text, const std::string& base_dir,
                                                          const std::string& default_name) {
  if (text.size() > kMaxScenarioFileBytes)
    return "the sweep spec is " + std::to_string(text.size()) + " bytes; at most " +
           std::to_string(kMaxScenarioFileBytes) + " are allowed";
  if (auto e = check_json_text(text)) return *e;
  try {
    return from_doc(json::parse(text), base_dir, default_name);
  } catch (const std::exception& e) {
    return std::string("cannot read the sweep spec (") + e.what() + ")";
  }
}

std::variant<SweepSpec, std::string> load_sweep_spec_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return io::quoted(path) + " is a directory, not a sweep spec";
  if (const auto size = std::filesystem::file_size(path, ec); !ec && size > kMaxScenarioFileBytes)
    return io::quoted(path) + " is " + std::to_string(size) + " bytes; a sweep spec may be at most " +
           std::to_string(kMaxScenarioFileBytes) + " bytes";
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot open sweep spec '" + path + "'";
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::filesystem::path p(path);
  auto r = sweep_spec_from_json(ss.str(), p.parent_path().string(), p.stem().string());
  if (auto* e = std::get_if<std::string>(&r)) return path + ": " + *e;
  return r;
}

json sweep_spec_canonical(const SweepSpec& spec) {
  json axes = json::array();
  for (const auto& a : spec.axes) axes.push_back(axis_canonical(a));
  json controllers = json::array();
  for (const auto k : spec.controllers) controllers.push_back(control::controller_name(k));
  json doc = {{"format", kSweepFormat},
              {"version", kSweepFormatVersion},
              {"name", spec.name},
              {"description", spec.description},
              {"base", scenario_to_json_value(spec.base_as_given)},
              {"controllers", controllers},
              {"axes", axes},
              {"seed", spec.seed},
              {"estimates", spec.estimates_nominal ? "nominal" : "follow_plant"}};
  if (spec.has_random_axes()) doc["points"] = spec.draws;
  return doc;
}

std::string sweep_spec_hash(const SweepSpec& spec) {
  const std::string text = sweep_spec_canonical(spec).dump(-1, ' ', false, json::error_handler_t::replace);
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace smc::model
