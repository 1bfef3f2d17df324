// Points of a sweep: index -> (controller, grid point, draw), the counter-based draws, the point's
// scenario, its results.csv row and its reproducing command (model/sweep.h).
#include <bit>
#include <cmath>
#include <numbers>

#include "io/csv.h"
#include "model/metrics.h"
#include "model/sweep.h"

namespace smc::model {

namespace {

// SplitMix64's finaliser: a bijective mix of 64 bits (Steele, Lea and Flood 2014).
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// 64 random bits of (seed, draw m, axis, stream): no state, so any draw can be made alone.
std::uint64_t counter_bits(std::uint64_t seed, std::uint64_t m, std::uint64_t axis, std::uint64_t stream) {
  return mix64(mix64(mix64(seed) ^ m) ^ ((axis << 8) | stream));
}

// (0, 1), never 0 or 1: the 53 high bits, centred.
double unit_open(std::uint64_t bits) {
  return (static_cast<double>(bits >> 11) + 0.5) * 0x1p-53;
}

// A keyed pseudo-random permutation of 0 .. n-1 (4-round Feistel network on the smallest even number of
// bits covering n, cycle-walking back into range; the domain is at most 4n, so a few rounds at most).
std::uint64_t permute(std::uint64_t i, std::uint64_t n, std::uint64_t key) {
  if (n <= 1) return 0;
  int bits = static_cast<int>(std::bit_width(n - 1));
  bits += bits & 1;
  if (bits < 2) bits = 2;
  const int half = bits / 2;
  const std::uint64_t mask = (std::uint64_t{1} << half) - 1;
  do {
    std::uint64_t l = i >> half, r = i & mask;
    for (std::uint64_t round = 0; round < 4; ++round) {
      const std::uint64_t f = mix64(key ^ (r + (round << 40))) & mask;
      const std::uint64_t t = l ^ f;
      l = r;
      r = t;
    }
    i = (l << half) | r;
  } while (i >= n);
  return i;
}

double normal_cdf(double x) {
  return 0.5 * std::erfc(-x / std::numbers::sqrt2);
}

// The standard normal quantile: Acklam's rational approximation (relative error 1.2e-9) and one Halley
// step on erfc, which brings it to about full double precision.
double normal_quantile(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01, -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  constexpr double p_low = 0.02425;
  double x;
  if (p < p_low || p > 1 - p_low) {
    const double q = std::sqrt(-2 * std::log(p < p_low ? p : 1 - p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
    if (p > 1 - p_low) x = -x;
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  const double e = normal_cdf(x) - p;
  const double u = e * std::sqrt(2 * std::numbers::pi) * std::exp(0.5 * x * x);
  return x - u / (1 + 0.5 * x * u);
}

// A standard normal truncated to [lo, hi] by inversion; the upper tail is drawn as the mirrored lower
// one, where the CDF keeps its precision.
double truncated_standard_normal(double lo, double hi, double u) {
  if (lo > 0) return -truncated_standard_normal(-hi, -lo, 1 - u);
  const double pa = normal_cdf(lo), pb = normal_cdf(hi);
  const double x = normal_quantile(pa + u * (pb - pa));
  return std::min(hi, std::max(lo, x));
}

void append_value(io::CsvWriter& w, const SweepAxis& a, double v) {
  if (const char* name = control::param_value_name(*a.key.spec, v)) {
    w.field(name);
  } else {
    w.number(v);
  }
}

// A word of a shell command, quoted when it holds anything but [A-Za-z0-9_./=:+-].
std::string shell_word(const std::string& s) {
  bool plain = !s.empty();
  for (const char c : s)
    plain = plain && ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                      c == '_' || c == '.' || c == '/' || c == '=' || c == ':' || c == '+' || c == '-');
  if (plain) return s;
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

double random_axis_value(const SweepSpec& spec, std::size_t axis, std::size_t m) {
  const SweepAxis& a = spec.axes[axis];
  const double u = unit_open(counter_bits(spec.seed, m, axis, 0));
  double v = 0;
  switch (a.kind) {
    case AxisKind::uniform:
      v = a.min + (a.max - a.min) * u;
      break;
    case AxisKind::log_uniform:
      v = std::exp(std::log(a.min) + (std::log(a.max) - std::log(a.min)) * u);
      break;
    case AxisKind::lhs: {
      const std::uint64_t n = spec.draws;
      const std::uint64_t stratum = permute(m % n, n, counter_bits(spec.seed, 0, axis, 1));
      v = a.min + (a.max - a.min) * ((static_cast<double>(stratum) + u) / static_cast<double>(n));
      break;
    }
    case AxisKind::normal:
      v = a.mean + a.sd * normal_quantile(u);
      break;
    case AxisKind::truncated_normal:
      v = a.mean + a.sd * truncated_standard_normal((a.min - a.mean) / a.sd, (a.max - a.mean) / a.sd, u);
      v = std::min(a.max, std::max(a.min, v));
      break;
    default:
      return a.values.empty() ? 0.0 : a.values.front();  // a grid axis: not drawn
  }
  return a.relative ? v * a.base_value : v;
}

SweepPoint sweep_point(const SweepSpec& spec, std::size_t k) {
  SweepPoint p;
  p.index = k;
  const std::size_t nc = spec.controllers.size();
  p.controller = spec.controllers[k % nc];
  p.draw = (k / nc) % spec.draws;
  p.grid_index = (k / nc / spec.draws) % spec.grid_size();
  p.values.resize(spec.axes.size());
  // The grid index in mixed radix, the last grid axis fastest.
  std::size_t g = p.grid_index;
  for (std::size_t i = spec.axes.size(); i-- > 0;) {
    const SweepAxis& a = spec.axes[i];
    if (!a.is_grid()) continue;
    p.values[i] = a.values[g % a.values.size()];
    g /= a.values.size();
  }
  for (std::size_t i = 0; i < spec.axes.size(); ++i)
    if (!spec.axes[i].is_grid()) p.values[i] = random_axis_value(spec, i, p.draw);
  return p;
}

namespace {
// The axes' values on s, load.condition first (it brings its preset, as on the command line).
std::optional<std::string> apply_values(const SweepSpec& spec, const std::vector<double>& values, Scenario& s,
                                        bool random_only) {
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t i = 0; i < spec.axes.size(); ++i) {
      const SweepAxis& a = spec.axes[i];
      if (a.key.is_load_condition() != (pass == 0) || (random_only && a.is_grid())) continue;
      if (auto e = set_scenario_value(s, a.key, values[i])) return "axes[" + std::to_string(i) + "]: " + *e;
    }
  return std::nullopt;
}

std::optional<std::string> validated(const Scenario& s) {
  const auto problems = validate_scenario(s);
  if (problems.empty()) return std::nullopt;
  std::string all;
  for (const auto& p : problems) all += (all.empty() ? "" : "; ") + p;
  return all;
}
}  // namespace

std::variant<Scenario, std::string> point_scenario(const SweepSpec& spec, const SweepPoint& p) {
  Scenario s = spec.base;
  s.controller = p.controller;
  if (auto e = apply_values(spec, p.values, s, false)) return *e;
  if (auto e = validated(s)) return *e;
  return s;
}

std::variant<Scenario, std::string> point_scenario(const SweepSpec& spec, std::size_t k) {
  return point_scenario(spec, sweep_point(spec, k));
}

std::optional<std::string> apply_random_draw(const SweepSpec& spec, std::size_t m, Scenario& s) {
  std::vector<double> values(spec.axes.size(), 0.0);
  for (std::size_t i = 0; i < spec.axes.size(); ++i) {
    if (spec.axes[i].is_grid()) continue;
    if (spec.axes[i].kind == AxisKind::lhs && m >= spec.draws)
      return "draw " + std::to_string(m) + ": an LHS axis (axes[" + std::to_string(i) + "]) has only " +
             std::to_string(spec.draws) + " draws";
    values[i] = random_axis_value(spec, i, m);
  }
  return apply_values(spec, values, s, true);
}

std::variant<std::vector<Scenario>, std::string> draw_scenarios(const SweepSpec& spec, const Scenario& s,
                                                                std::size_t first, std::size_t count) {
  std::vector<Scenario> out;
  out.reserve(count);
  for (std::size_t m = first; m < first + count; ++m) {
    Scenario d = s;
    if (auto e = apply_random_draw(spec, m, d)) return "draw " + std::to_string(m) + ": " + *e;
    if (auto e = validated(d)) return "draw " + std::to_string(m) + ": " + *e;
    out.push_back(std::move(d));
  }
  return out;
}

const char* point_status_name(PointStatus s) {
  switch (s) {
    case PointStatus::tracked:
      return "tracked";
    case PointStatus::untracked:
      return "untracked";
    case PointStatus::diverged:
      return "diverged";
    case PointStatus::tripped:
      return "tripped";
    case PointStatus::invalid:
      break;
  }
  return "invalid";
}

PointResult run_point(const SweepSpec& spec, std::size_t k, const std::atomic<bool>* stop) {
  PointResult r;
  auto s = point_scenario(spec, k);
  if (auto* e = std::get_if<std::string>(&s)) {
    r.status = PointStatus::invalid;
    r.cause = *e;
    return r;
  }
  r.report = run_scenario(std::get<Scenario>(s), nullptr, stop);
  const auto end = r.report.outcome.end;
  r.status = end == RunOutcome::End::diverged  ? PointStatus::diverged
             : end == RunOutcome::End::tripped ? PointStatus::tripped
             : r.report.verdict.empty()        ? PointStatus::tracked
                                               : PointStatus::untracked;
  r.cause = r.report.verdict;
  return r;
}

std::string sweep_csv_header(const SweepSpec& spec) {
  std::string out;
  io::CsvWriter w(out);
  w.field("index").field("controller");
  for (const auto& a : spec.axes) w.field(a.key.path());
  w.field("status").field("t_end_s").field("samples");
  for (const auto& f : kMetricFields) w.field(f.key);
  w.field("cause");
  w.end_row();
  return out;
}

std::string sweep_csv_row(const SweepSpec& spec, const SweepPoint& p, const PointResult& r) {
  std::string out;
  io::CsvWriter w(out);
  w.integer(static_cast<std::uint64_t>(p.index)).field(control::controller_name(p.controller));
  for (std::size_t i = 0; i < spec.axes.size(); ++i) append_value(w, spec.axes[i], p.values[i]);
  w.field(point_status_name(r.status));
  if (r.status == PointStatus::invalid) {
    w.field("").field("");
    for (std::size_t i = 0; i < std::size(kMetricFields); ++i) w.field("");
  } else {
    w.number(r.report.outcome.t_end_s).integer(static_cast<std::int64_t>(r.report.metrics.samples));
    for (const auto& f : kMetricFields) w.number(r.report.metrics.*(f.field));
  }
  // One line per row: a cause never holds a line break (merge and resume read lines).
  std::string cause = r.cause;
  for (char& c : cause)
    if (c == '\n' || c == '\r') c = ' ';
  w.field(cause);
  w.end_row();
  return out;
}

std::string point_command(const SweepSpec& spec, const SweepPoint& p, const std::string& base_json,
                          const std::string& out_dir) {
  std::string cmd =
      "smc-sim run " + shell_word(base_json) + " --controller " + control::controller_name(p.controller);
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t i = 0; i < spec.axes.size(); ++i) {
      const SweepAxis& a = spec.axes[i];
      if (a.key.is_load_condition() != (pass == 0)) continue;
      std::string v;
      io::CsvWriter w(v);
      append_value(w, a, p.values[i]);
      cmd += " --set " + shell_word(a.key.path() + "=" + v);
    }
  return cmd + " --out " + shell_word(out_dir);
}

}  // namespace smc::model
