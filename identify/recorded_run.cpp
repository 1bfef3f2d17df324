#include "identify/recorded_run.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/csv.h"
#include "model/scenario_io.h"

namespace smc::identify {

namespace {

namespace fs = std::filesystem;

// What a recording may make the program hold: smc-sim's longest run is about 0.9 GB of CSV.
constexpr std::uintmax_t kMaxRecordingBytes = std::uintmax_t{2} << 30;

double position_period_s(const model::Scenario& s) {
  return static_cast<double>(s.drive.position_divider) / static_cast<double>(s.drive.f_current_Hz);
}

// "theta [rad]" -> "theta"
std::string_view column_name(std::string_view header) {
  const auto at = header.rfind(" [");
  return io::trim(at == std::string_view::npos ? header : header.substr(0, at));
}

// The whole file, or false with `error` naming it.
bool read_text(const fs::path& p, std::string& out, std::string& error) {
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  if (ec) {
    error = "cannot read " + p.string() + ": " + ec.message();
    return false;
  }
  if (size > kMaxRecordingBytes) {
    error = p.string();
    error += " is larger than 2 GiB: not a recording";
    return false;
  }
  std::ifstream in(p, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) {
    error = "cannot read " + p.string();
    return false;
  }
  out = text.str();
  return true;
}

}  // namespace

double RecordedRun::max_abs_omega() const {
  double m = 0.0;
  if (has[1]) {
    for (const double w : measured[1])
      if (std::isfinite(w)) m = std::max(m, std::abs(w));
  } else if (has[0]) {
    // Without a speed column: the angle's largest step between rows over its time.
    const double T_pos = position_period_s(scenario);
    for (std::size_t i = 1; i < rows(); ++i)
      if (std::isfinite(measured[0][i]) && std::isfinite(measured[0][i - 1]))
        m = std::max(m, std::abs(measured[0][i] - measured[0][i - 1]) /
                            (static_cast<double>(tick[i] - tick[i - 1]) * T_pos));
  }
  return m;
}

model::Scenario scenario_for_replay(model::Scenario s) {
  s.drive = model::effective_drive(s);
  s.sim.estimates_follow_plant = 0.0;
  s.sim.output_divider = 1.0;
  return s;
}

RecordedRun recorded_run_from_samples(std::string name, const model::Scenario& scenario,
                                      const std::vector<model::Sample>& samples) {
  RecordedRun r;
  r.name = std::move(name);
  r.scenario = scenario_for_replay(scenario);
  r.as_given = scenario;
  const long every = std::lround(scenario.sim.output_divider);
  r.has_gaps = every != 1;
  r.has.fill(true);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    r.tick.push_back(static_cast<long>(i) * every);
    r.i_qse_ref_A.push_back(samples[i].i_qse_ref_A);
    for (std::size_t c = 0; c < kFitChannelCount; ++c) r.measured[c].push_back(samples[i].*kFitFields[c]);
  }
  return r;
}

std::variant<RecordedRun, std::string> parse_recorded_run(std::string name, std::string_view csv_text,
                                                          const model::Scenario& scenario) {
  RecordedRun r;
  r.name = std::move(name);
  r.scenario = scenario_for_replay(scenario);
  r.as_given = scenario;
  const auto fail = [&](const std::string& why) {
    return std::variant<RecordedRun, std::string>{r.name + ": " + why};
  };
  io::CsvReader reader(csv_text);
  io::CsvRecord rec;
  if (!reader.next(rec))
    return fail(reader.error() ? reader.error()->text() : std::string("no header line (an empty file)"));
  long t_col = -1, ref_col = -1;
  std::array<long, kFitChannelCount> col{};
  col.fill(-1);
  for (std::size_t f = 0; f < rec.fields.size(); ++f) {
    const std::string_view n = column_name(rec.fields[f]);
    if (n == "t") t_col = static_cast<long>(f);
    if (n == "i_qse_ref") ref_col = static_cast<long>(f);
    for (std::size_t c = 0; c < kFitChannelCount; ++c)
      if (n == kFitChannels[c]) col[c] = static_cast<long>(f);
  }
  if (t_col < 0) return fail("no column \"t [s]\": not a samples.csv or a recording");
  if (ref_col < 0)
    return fail(
        "no column \"i_qse_ref [A]\": the current command the drive applied is what drives the model in the "
        "fit");
  for (std::size_t c = 0; c < kFitChannelCount; ++c) r.has[c] = col[c] >= 0;
  if (std::none_of(r.has.begin(), r.has.end(), [](bool b) { return b; }))
    return fail("none of the measured columns theta, omega, i_dse, i_qse, v_dse, v_qse: nothing to fit");

  const double T_pos = position_period_s(r.scenario);
  double t0 = 0.0;
  while (reader.next(rec)) {
    if (!rec.terminated) break;  // a last line cut short by a crash
    const auto field = [&](long f, double& v) {
      return f < static_cast<long>(rec.fields.size()) &&
             io::parse_number(rec.fields[static_cast<std::size_t>(f)], v);
    };
    double t = 0.0, ref = 0.0;
    if (!field(t_col, t) || !std::isfinite(t))
      return fail("line " + std::to_string(rec.line) + ": t is not a number");
    if (!field(ref_col, ref) || !std::isfinite(ref))
      return fail("line " + std::to_string(rec.line) + ": i_qse_ref is not a finite number");
    if (r.tick.empty()) t0 = t;
    const double k_real = (t - t0) / T_pos;
    const long k = std::lround(k_real);
    if (std::abs(k_real - static_cast<double>(k)) > 0.01)
      return fail("line " + std::to_string(rec.line) + ": t = " + io::format_number(t) +
                  " s is not on the drive's position ticks (T_pos = " + io::format_number(T_pos) +
                  " s of the scenario's drive.f_current_Hz / drive.position_divider)");
    if (!r.tick.empty() && k <= r.tick.back())
      return fail("line " + std::to_string(rec.line) + ": t does not increase");
    if (!r.tick.empty() && k != r.tick.back() + 1) r.has_gaps = true;
    r.tick.push_back(k);
    r.i_qse_ref_A.push_back(ref);
    for (std::size_t c = 0; c < kFitChannelCount; ++c) {
      double v = std::nan("");
      if (r.has[c] && !field(col[c], v)) v = std::nan("");
      r.measured[c].push_back(v);
    }
  }
  if (reader.error()) return fail(reader.error()->text());
  if (r.tick.empty()) return fail("no samples");
  return r;
}

std::variant<RecordedRun, std::string> load_recorded_run(const std::string& path,
                                                         const model::Scenario* scenario) {
  using Result = std::variant<RecordedRun, std::string>;
  fs::path csv = path;
  std::error_code ec;
  if (fs::is_directory(csv, ec)) {
    if (fs::exists(csv / "samples.csv"))
      csv /= "samples.csv";
    else if (fs::exists(csv / "recording.csv"))
      csv /= "recording.csv";
    else
      return Result{"'" + path +
                    "' holds neither samples.csv (smc-sim run) nor recording.csv (smc-link run)"};
  } else if (!fs::exists(csv, ec)) {
    return Result{"'" + path + "' does not exist"};
  }
  model::Scenario s;
  if (scenario) {
    s = *scenario;
  } else {
    const fs::path report = csv.parent_path() / "run.json";
    if (!fs::exists(report, ec))
      return Result{
          "'" + csv.string() +
          "' has no run.json beside it with the scenario it was run with: give it with --scenario FILE"};
    std::string text, error;
    if (!read_text(report, text, error)) return Result{error};
    const auto doc = nlohmann::json::parse(text, nullptr, false);
    if (doc.is_discarded() || !doc.is_object() || !doc.contains("scenario"))
      return Result{
          "'" + report.string() +
          "' holds no \"scenario\" (smc-link's run.json does not: give the scenario with --scenario FILE)"};
    auto parsed = model::scenario_from_json(doc["scenario"].dump());
    if (auto* e = std::get_if<std::string>(&parsed)) return Result{report.string() + ": scenario: " + *e};
    s = std::get<model::Scenario>(std::move(parsed));
  }
  if (const auto errors = model::validate_scenario(s); !errors.empty())
    return Result{csv.string() + ": its scenario is invalid: " + errors.front()};
  std::string text, error;
  if (!read_text(csv, text, error)) return Result{error};
  return parse_recorded_run(csv.string(), text, s);
}

}  // namespace smc::identify
