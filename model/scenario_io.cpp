#include "model/scenario_io.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/csv.h"
#include "model/json_check.h"

namespace smc::model {

using nlohmann::json;

namespace {

constexpr const char* kFormat = "smc-workbench-scenario";

const auto& kConditionNames = kLoadConditionNameList;

json number_to_json(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

// "average or pwm", "cos1, smooth, ... or table": an enumeration row's names for a message.
std::string names_text(const control::ParamNames& n) {
  std::string out;
  for (std::size_t i = 0; i < n.count; ++i)
    out += (i == 0 ? "" : i + 1 == n.count ? " or " : ", ") + std::string(n.names[i]);
  return out;
}

std::optional<double> json_to_number(const json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const auto& s = j.get_ref<const std::string&>();
    if (s == "inf") return INFINITY;
    if (s == "-inf") return -INFINITY;
  }
  return std::nullopt;
}

template <typename S, typename V>
json group_to_json(std::span<const FieldSpec<S, V>> table, const S& s) {
  json g = json::object();
  for (const auto& row : table) {
    const double v = static_cast<double>(s.*row.field);
    const char* name = control::param_value_name(row.spec, v);
    g[row.spec.key] = name != nullptr ? json(name) : number_to_json(v);
  }
  return g;
}

// Reads the group's keys into s; `by_symbol` accepts the paper's symbols (version 1 documents).
template <typename S, typename V>
std::optional<std::string> group_from_json(const char* group, std::span<const FieldSpec<S, V>> table,
                                           const json& g, S& s, bool by_symbol) {
  if (!g.is_object()) return std::string(group) + " must be an object";
  for (const auto& [key, value] : g.items()) {
    const FieldSpec<S, V>* row = nullptr;
    for (const auto& r : table)
      if (key == r.spec.key || (by_symbol && key == r.spec.symbol)) row = &r;
    if (row == nullptr) return "unknown key " + std::string(group) + "." + key;
    // Looked up by the row, so that a version-1 symbol such as "ref" takes the row's names too.
    const auto num = param_value_from_json(row->spec, value, std::string(group) + "." + key);
    if (const auto* e = std::get_if<std::string>(&num)) return *e;
    if (auto err = set_param(table, s, row->spec.key, std::get<double>(num)))
      return std::string(group) + "." + *err;
  }
  return std::nullopt;
}

// [+-]digits[.digits][e[+-]digits] (or .digits): what a person means by a number.
bool is_decimal_number(std::string_view s) {
  std::size_t i = 0;
  const auto digits = [&] {
    const std::size_t from = i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
    return i - from;
  };
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t mantissa = digits();
  if (i < s.size() && s[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == s.size();
}

std::string rows_to_csv(const json& rows, const char* what, std::size_t min_cols, std::size_t max_cols,
                        std::string& error) {
  if (!rows.is_array()) {
    error = std::string(what) + " must be an array of rows";
    return {};
  }
  std::string csv;
  io::CsvWriter w(csv);
  std::size_t line = 0;
  for (const auto& r : rows) {
    ++line;
    if (!r.is_array() || r.size() < min_cols || r.size() > max_cols) {
      error = std::string(what) + " row " + std::to_string(line) + " must have " + std::to_string(min_cols) +
              (min_cols == max_cols ? "" : " to " + std::to_string(max_cols)) + " numbers";
      return {};
    }
    for (std::size_t k = 0; k < r.size(); ++k) {
      if (!r[k].is_number()) {
        error = std::string(what) + " row " + std::to_string(line) + " holds a non-number";
        return {};
      }
      w.number(r[k].get<double>());
    }
    w.end_row();
  }
  return csv;
}

// Version 1 -> 2: "condition" moved into the load group (which must then be an object or absent:
// json's operator[] throws on any other type).
std::optional<std::string> migrate_v1(json& doc) {
  if (doc.contains("condition")) {
    if (doc.contains("load") && !doc["load"].is_object())
      return std::string("load must be an object (got ") + doc["load"].type_name() + ")";
    doc["load"]["condition"] = doc["condition"];
    doc.erase("condition");
  }
  doc["version"] = 2;
  return std::nullopt;
}

// "version": an integer 1 .. kScenarioFormatVersion, compared in 64 bits so that 4294967298 cannot
// wrap to 2 in an int.
std::variant<int, std::string> read_version(const json& v) {
  const std::string allowed = "1 to " + std::to_string(kScenarioFormatVersion);
  if (!v.is_number_integer()) return "\"version\" must be an integer (" + allowed + ")";
  const bool too_new = v.is_number_unsigned() ? v.get<std::uint64_t>() > kScenarioFormatVersion
                                              : v.get<std::int64_t>() > kScenarioFormatVersion;
  if (too_new)
    return "scenario format version " + v.dump() + " is newer than this program understands (" + allowed +
           "); update SMC Workbench";
  if (v.get<std::int64_t>() < 1)
    return "scenario format version " + v.dump() + " is not valid (" + allowed + ")";
  return static_cast<int>(v.get<std::int64_t>());
}

std::variant<Scenario, std::string> from_doc(json doc) {
  if (!doc.is_object()) return std::string("a scenario must be a JSON object");
  if (!doc.contains("format") || doc["format"] != kFormat)
    return std::string("not a scenario document (\"format\" must be \"") + kFormat + "\")";
  const auto read = read_version(doc.contains("version") ? doc["version"] : json());
  if (const auto* e = std::get_if<std::string>(&read)) return *e;
  const int version = std::get<int>(read);
  const bool by_symbol = version == 1;
  if (version == 1)
    if (auto e = migrate_v1(doc)) return *e;

  Scenario s;
  for (const auto& [key, value] : doc.items()) {
    std::optional<std::string> err;
    if (key == "format" || key == "version") continue;
    if (key == "name" || key == "description") {
      if (!value.is_string()) return key + " must be a string";
      const std::size_t max = key == "name" ? kMaxNameChars : kMaxDescriptionChars;
      const auto& text = value.get_ref<const std::string&>();
      if (text.size() > max)
        return key + " is " + std::to_string(text.size()) + " bytes long; at most " + std::to_string(max) +
               " are allowed";
      (key == "name" ? s.name : s.description) = text;
    } else if (key == "controller") {
      control::ControllerKind k{};
      if (!value.is_string() || !control::parse_controller(value.get<std::string>().c_str(), k)) {
        std::string names;
        for (const auto c : control::kAllControllerKinds)
          names += (names.empty() ? "" : ", ") + std::string(control::controller_name(c));
        return "controller must be one of " + names;
      }
      s.controller = k;
    } else if (key == "plant") {
      err = group_from_json("plant", plant_param_table(), value, s.plant, by_symbol);
    } else if (key == "inverter") {
      err = group_from_json("inverter", inverter_param_table(), value, s.inverter, by_symbol);
    } else if (key == "sensors") {
      err = group_from_json("sensors", sensor_param_table(), value, s.sensors, by_symbol);
    } else if (key == "load") {
      // The condition's preset first, then the document's explicit values over it.
      if (value.is_object() && value.contains("condition")) {
        LoadParams tmp;
        if (auto e = group_from_json("load", load_param_table(), json{{"condition", value["condition"]}}, tmp,
                                     false))
          return *e;
        s.load = load_preset(load_condition(tmp));
      }
      err = group_from_json("load", load_param_table(), value, s.load, by_symbol);
    } else if (key == "drive") {
      err = group_from_json("drive", control::drive_param_table(), value, s.drive, by_symbol);
    } else if (key == "gains") {
      err = group_from_json("gains", control::controller_gain_table(), value, s.gains, by_symbol);
    } else if (key == "reference") {
      err = group_from_json("reference", control::reference_param_table(), value, s.reference, by_symbol);
    } else if (key == "sim") {
      err = group_from_json("sim", sim_param_table(), value, s.sim, by_symbol);
    } else if (key == "ident") {
      err = group_from_json("ident", control::ident_param_table(), value, s.ident, by_symbol);
    } else if (key == "excite") {
      err = group_from_json("excite", control::excite_param_table(), value, s.excite, by_symbol);
    } else if (key == "load_profile") {
      std::string e;
      const auto csv = rows_to_csv(value, "load_profile", 2, 2, e);
      if (!e.empty()) return e;
      auto p = parse_load_profile_csv(csv);
      if (auto* msg = std::get_if<std::string>(&p)) return "load_profile: " + *msg;
      s.load_profile = std::get<LoadProfile>(std::move(p));
    } else if (key == "reference_table") {
      std::string e;
      const auto csv = rows_to_csv(value, "reference_table", 2, 4, e);
      if (!e.empty()) return e;
      auto t = parse_reference_table_csv(csv);
      if (auto* msg = std::get_if<std::string>(&t)) return "reference_table: " + *msg;
      s.reference_table = std::get<OwnedReferenceTable>(std::move(t));
    } else {
      return "unknown key " + key;
    }
    if (err) return *err;
  }
  // Every problem, not just the first, so that one edit of the file can fix them all.
  const auto problems = validate_scenario(s);
  if (!problems.empty()) {
    std::string all;
    for (const auto& p : problems) all += (all.empty() ? "" : "; ") + p;
    return all;
  }
  return s;
}

}  // namespace

std::variant<double, std::string> param_value_from_json(const control::ParamSpec& spec, const json& value,
                                                        const std::string& where) {
  // An enumeration row takes its names and, as files before names did, its numbers; a string that
  // is no name is refused with the names it could be.
  json v = value;
  if (value.is_string() && spec.names != nullptr) {
    const auto& name = value.get_ref<const std::string&>();
    double index = 0;
    const bool alias = std::string_view(spec.key) == "condition" && name == "high-inertia";
    if (alias) index = static_cast<double>(LoadCondition::high_inertia);
    if (!alias && !control::parse_param_name(spec, name.c_str(), index)) {
      const auto dot = where.rfind('.');
      return where.substr(0, dot == std::string::npos ? 0 : dot + 1) + spec.key + ": unknown value '" + name +
             "' (" + names_text(*spec.names) + ")";
    }
    v = index;
  }
  const auto num = json_to_number(v);
  if (!num)
    return where + " must be a number (decimal, or \"inf\"; got " +
           (value.is_string() ? "the string '" + value.get<std::string>() + "'"
                              : std::string(value.type_name())) +
           ")";
  return *num;
}

const char* load_condition_name(LoadCondition c) {
  const auto i = static_cast<std::size_t>(c);
  return i < 4 ? kConditionNames[i] : "?";
}

std::optional<LoadCondition> parse_load_condition(std::string_view name) {
  for (std::size_t i = 0; i < 4; ++i)
    if (name == kConditionNames[i]) return static_cast<LoadCondition>(i);
  if (name == "high-inertia") return LoadCondition::high_inertia;
  return std::nullopt;
}

std::variant<Scenario, std::string> scenario_from_json(std::string_view text) {
  // Syntax (the parser's own message: a truncated file says "unexpected end of input"), numbers
  // beyond a double, duplicate keys and deep nesting are refused before the document is built.
  if (text.size() > kMaxScenarioFileBytes)
    return "the scenario is " + std::to_string(text.size()) + " bytes; at most " +
           std::to_string(kMaxScenarioFileBytes) + " are allowed";
  if (auto e = check_json_text(text)) return *e;
  try {
    return from_doc(json::parse(text));
  } catch (const std::exception& e) {
    // Every access above is checked; this is a net so that no file can abort a program.
    return std::string("cannot read the scenario (") + e.what() + ")";
  }
}

std::variant<Scenario, std::string> scenario_from_json_value(const json& doc) {
  try {
    return from_doc(doc);
  } catch (const std::exception& e) {
    return std::string("cannot read the scenario (") + e.what() + ")";
  }
}

std::string scenario_to_json(const Scenario& s) {
  // A name from a file was valid UTF-8; replace rather than throw should one not be.
  return scenario_to_json_value(s).dump(2, ' ', false, json::error_handler_t::replace) + "\n";
}

json scenario_to_json_value(const Scenario& s) {
  json doc;
  doc["format"] = kFormat;
  doc["version"] = kScenarioFormatVersion;
  doc["name"] = s.name;
  doc["description"] = s.description;
  doc["controller"] = control::controller_name(s.controller);
  doc["plant"] = group_to_json(plant_param_table(), s.plant);
  doc["inverter"] = group_to_json(inverter_param_table(), s.inverter);
  doc["sensors"] = group_to_json(sensor_param_table(), s.sensors);
  doc["load"] = group_to_json(load_param_table(), s.load);
  doc["drive"] = group_to_json(control::drive_param_table(), s.drive);
  doc["gains"] = group_to_json(control::controller_gain_table(), s.gains);
  doc["reference"] = group_to_json(control::reference_param_table(), s.reference);
  doc["sim"] = group_to_json(sim_param_table(), s.sim);
  // Only a test's scenario (identification or commissioning) has the group (every other document stays as it was).
  if (control::ident_active(s.ident))
    doc["ident"] = group_to_json(control::ident_param_table(), s.ident);
  if (control::excite_signal(s.excite) != control::ExciteSignal::off)
    doc["excite"] = group_to_json(control::excite_param_table(), s.excite);
  if (s.load_profile) {
    json rows = json::array();
    for (const auto& p : s.load_profile->points) rows.push_back({p.t_s, p.T_N_m});
    doc["load_profile"] = rows;
  }
  if (s.reference_table) {
    json rows = json::array();
    const auto& t = *s.reference_table;
    // The columns the table was given: derived ones are derived again on reading. (A derived alpha,
    // the Hermite interpolant's, need not pass the check of a given one: such a file did not read.)
    for (std::size_t k = 0; k < t.t.size(); ++k) {
      json row = {t.t[k], t.theta[k]};
      if (!t.omega_derived) row.push_back(t.omega[k]);
      if (!t.omega_derived && !t.alpha_derived) row.push_back(t.alpha[k]);
      rows.push_back(std::move(row));
    }
    doc["reference_table"] = rows;
  }
  return doc;
}

std::variant<Scenario, std::string> load_scenario_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return "'" + path + "' is a directory, not a scenario file";
  if (const auto size = std::filesystem::file_size(path, ec); !ec && size > kMaxScenarioFileBytes)
    return "'" + path + "' is " + std::to_string(size) + " bytes; a scenario file may be at most " +
           std::to_string(kMaxScenarioFileBytes) + " bytes (64 MiB)";
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot open scenario '" + path + "'";
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return "cannot read scenario '" + path + "'";
  auto r = scenario_from_json(ss.str());
  if (auto* e = std::get_if<std::string>(&r)) return path + ": " + *e;
  return r;
}

std::optional<std::string> apply_scenario_override(Scenario& s, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    return "expected key=value, got '" + std::string(assignment) + "'";
  const std::string path(assignment.substr(0, eq));
  const std::string text(assignment.substr(eq + 1));
  if (path == "controller") {
    control::ControllerKind k{};
    if (!control::parse_controller(text.c_str(), k)) return "unknown controller '" + text + "'";
    s.controller = k;
    return std::nullopt;
  }
  json value;
  if (is_decimal_number(text)) {
    // Decimal only: strtod would also read "0x10" as 16 and "nan" or "infinity".
    const std::string_view digits = text.front() == '+' ? std::string_view(text).substr(1) : text;
    double num = 0.0;
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), num);
    if (ec != std::errc() || ptr != digits.data() + digits.size())
      return path + ": " + text +
             " is outside the range of a double (magnitudes from 2.2e-308 to 1.8e308, or 0)";
    value = num;
  } else {
    value = text;  // "inf", or a name for condition / ref_kind; anything else is refused by name
  }

  // Build a one-key document over the current scenario and read it back through the same path.
  json doc = json::parse(scenario_to_json(s));
  if (!doc.contains("ident")) doc["ident"] = group_to_json(control::ident_param_table(), s.ident);
  if (!doc.contains("excite")) doc["excite"] = group_to_json(control::excite_param_table(), s.excite);
  std::string group, key;
  const auto dot = path.find('.');
  if (dot != std::string::npos) {
    group = path.substr(0, dot);
    key = path.substr(dot + 1);
  } else {
    int hits = 0;
    for (const char* g :
         {"plant", "inverter", "sensors", "load", "drive", "gains", "reference", "sim", "ident", "excite"})
      if (doc[g].contains(path)) {
        group = g;
        ++hits;
      }
    if (hits != 1)
      return hits == 0 ? "unknown parameter '" + path + "'"
                       : "'" + path + "' is ambiguous; write group." + path;
    key = path;
  }
  if (!doc.contains(group) || !doc[group].is_object()) return "unknown group '" + group + "'";
  if (!doc[group].contains(key)) return "unknown key " + group + "." + key;
  if (group == "load" && key == "condition") {
    // A new condition brings its preset, like choosing it in a file.
    doc["load"] = json{{"condition", value}};
  } else {
    doc[group][key] = value;
  }
  std::variant<Scenario, std::string> r;
  try {
    r = from_doc(std::move(doc));
  } catch (const std::exception& e) {  // the same net as for files: no assignment aborts a program
    return std::string("cannot apply '") + std::string(assignment) + "' (" + e.what() + ")";
  }
  if (auto* e = std::get_if<std::string>(&r)) return *e;
  s = std::get<Scenario>(std::move(r));
  return std::nullopt;
}

}  // namespace smc::model
