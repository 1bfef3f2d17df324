#include "model/load.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "io/csv.h"

namespace smc::model {

#define SMC_LOAD_ROW(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) \
  {SMC_PARAM_SPEC(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help), &LoadParams::name},

namespace {
const FieldSpec<LoadParams> kLoadTable[] = {SMC_LOAD_PARAMS(SMC_LOAD_ROW)};

std::string at_line(std::size_t line) {
  return "load profile, line " + std::to_string(line) + ": ";
}

std::string fmt(double v) {
  return io::format_number(v);
}

}  // namespace

std::span<const FieldSpec<LoadParams>> load_param_table() {
  return kLoadTable;
}

LoadParams load_preset(LoadCondition c) {
  LoadParams p;
  p.condition = static_cast<double>(static_cast<int>(c));
  p.J_added_kg_m2 = 0.0;
  p.T0_N_m = 0.0;
  switch (c) {
    case LoadCondition::nominal:
      break;
    case LoadCondition::high_inertia:
      p.J_added_kg_m2 = 0.06;
      break;  // flywheel equal to the rotor
    case LoadCondition::dc_load:
      p.T0_N_m = 0.25 * kRatedTorque_N_m;
      p.ripple_ratio = 0.1;
      p.ripple_Hz = 100.0;
      break;
    case LoadCondition::user_profile:
      break;
  }
  return p;
}

LoadParams full_rated_dc_load() {
  LoadParams p = load_preset(LoadCondition::dc_load);
  p.T0_N_m = kRatedTorque_N_m;
  return p;
}

double LoadProfile::torque_at(double t_s) const {
  if (points.empty()) return 0.0;
  if (t_s <= points.front().t_s) return points.front().T_N_m;
  if (t_s >= points.back().t_s) return points.back().T_N_m;
  const auto hi = std::upper_bound(points.begin(), points.end(), t_s,
                                   [](double t, const LoadPoint& pt) { return t < pt.t_s; });
  const auto lo = hi - 1;
  const double w = (t_s - lo->t_s) / (hi->t_s - lo->t_s);
  return lo->T_N_m + w * (hi->T_N_m - lo->T_N_m);
}

std::variant<LoadProfile, std::string> parse_load_profile_csv(std::string_view text) {
  LoadProfile profile;
  io::CsvOptions opt;
  opt.inline_comments = true;
  io::CsvReader reader(text, opt);
  io::CsvRecord rec;
  bool seen_content = false;
  while (reader.next(rec)) {
    const auto& fields = rec.fields;
    const std::size_t line_no = rec.line;
    double values[2] = {0.0, 0.0};
    const bool first_content = !seen_content;
    seen_content = true;
    if (first_content) {
      // A header has no number in it; a first line with some numbers is data and is checked as such.
      bool any_number = false;
      for (const auto& f : fields) any_number = any_number || io::parse_finite(f, values[0]);
      if (!any_number) continue;
    }
    if (fields.size() != 2)
      return at_line(line_no) + "expected 2 columns (time [s], torque [N m]) separated by a comma, found " +
             std::to_string(fields.size());
    const char* names[2] = {"time", "torque"};
    for (std::size_t k = 0; k < 2; ++k)
      if (!io::parse_finite(fields[k], values[k]))
        return at_line(line_no) + names[k] + " '" + fields[k] + "' in column " +
               std::to_string(rec.columns[k]) + " is not a finite number";
    const double bounds[2] = {kProfileMaxAbsTime_s, kProfileMaxAbsTorque_N_m};
    const char* units[2] = {"s", "N m"};
    for (std::size_t k = 0; k < 2; ++k)
      if (!(std::abs(values[k]) <= bounds[k]))
        return at_line(line_no) + names[k] + " " + fmt(values[k]) + " " + units[k] +
               " is outside the allowed [-" + fmt(bounds[k]) + ", " + fmt(bounds[k]) + "] " + units[k];
    if (!profile.points.empty() && !(values[0] > profile.points.back().t_s))
      return at_line(line_no) + "time " + fmt(values[0]) + " s is not after the previous time " +
             fmt(profile.points.back().t_s) + " s (times must increase strictly)";
    profile.points.push_back({values[0], values[1]});
  }
  if (const auto& e = reader.error()) return "load profile, " + e->text();
  if (profile.points.empty())
    return "load profile: no data rows in " + std::to_string(reader.lines()) +
           " line(s); expected lines 'time [s], torque [N m]'";
  return profile;
}

std::variant<LoadProfile, std::string> read_load_profile_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return "'" + path + "' is a directory, not a load profile";
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot open load profile '" + path + "'";
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) return "cannot read load profile '" + path + "'";
  auto result = parse_load_profile_csv(buf.str());
  if (auto* err = std::get_if<std::string>(&result)) *err = path + ": " + *err;
  return result;
}

std::vector<std::string> validate_load(const LoadParams& p, const LoadProfile* profile) {
  auto errors = validate_params(load_param_table(), p);
  if (static_cast<int>(p.condition) == static_cast<int>(LoadCondition::user_profile) &&
      (profile == nullptr || profile->points.empty()))
    errors.emplace_back("condition = 3 (user torque profile) needs a load profile file");
  return errors;
}

double load_ramp(const LoadParams& p, double t_s) {
  if (p.ramp_duration_s <= 0.0) return t_s >= p.ramp_start_s ? 1.0 : 0.0;
  return std::clamp((t_s - p.ramp_start_s) / p.ramp_duration_s, 0.0, 1.0);
}

double load_torque_N_m(const LoadParams& p, const LoadProfile* profile, double t_s) {
  switch (static_cast<int>(p.condition)) {
    case static_cast<int>(LoadCondition::dc_load):
      return p.T0_N_m * load_ramp(p, t_s) *
             (1.0 + p.ripple_ratio * std::sin(2.0 * std::numbers::pi * p.ripple_Hz * t_s));
    case static_cast<int>(LoadCondition::user_profile):
      return profile != nullptr ? profile->torque_at(t_s) : 0.0;
    default:
      return 0.0;  // nominal and high inertia: no active torque (load_has_torque)
  }
}

}  // namespace smc::model
