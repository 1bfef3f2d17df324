#include "control/reference.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace smc::control {

namespace {

#define SMC_REFERENCE_ROW(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) \
  {SMC_PARAM_SPEC(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help), &ReferenceParams::name},
constexpr FieldSpec<ReferenceParams, real_t> kReferenceTable[] = {SMC_REFERENCE_PARAMS(SMC_REFERENCE_ROW)};
#undef SMC_REFERENCE_ROW

constexpr const auto& kKindNames = kReferenceKindNameList;

constexpr real_t kTwoPi = static_cast<real_t>(2.0 * std::numbers::pi);
constexpr ReferenceSample kZero{real_t(0), real_t(0), real_t(0)};

ReferenceSample cos1_at(const ReferenceParams& p, real_t t) noexcept {
  const real_t T = p.cos_T_s;
  if (!(T > real_t(0)) || t < real_t(0) || t > T) return kZero;
  const real_t w = kTwoPi / T;
  const real_t c = std::cos(w * t);
  const real_t s = std::sin(w * t);
  return {p.cos_A_rad * (real_t(1) - c), p.cos_A_rad * w * s, p.cos_A_rad * w * w * c};
}

ReferenceSample smooth_at(const ReferenceParams& p, real_t t) noexcept {
  const real_t T = p.cos_T_s;
  if (!(T > real_t(0)) || t < real_t(0) || t > T) return kZero;
  // Mirror the way back onto the way out: u runs 0 -> 1 -> 0, du/dt = +-2/T.
  const bool back = t > real_t(0.5) * T;
  const real_t u = back ? real_t(2) - real_t(2) * t / T : real_t(2) * t / T;
  const real_t du_dt = (back ? real_t(-2) : real_t(2)) / T;
  const real_t u2 = u * u;
  const real_t S = u2 * u * (real_t(10) + u * (real_t(-15) + real_t(6) * u));
  const real_t dS = real_t(30) * u2 * (real_t(1) - u) * (real_t(1) - u);
  const real_t d2S = real_t(60) * u * (real_t(1) - u) * (real_t(1) - real_t(2) * u);
  const real_t two_A = real_t(2) * p.cos_A_rad;
  return {two_A * S, two_A * dS * du_dt, two_A * d2S * du_dt * du_dt};
}

struct TrapezoidShape {
  real_t sign, a, v_peak, t_acc, t_cruise, total, distance;
};

TrapezoidShape trapezoid_shape(const ReferenceParams& p) noexcept {
  TrapezoidShape s{};
  const real_t D = std::abs(p.trap_distance_rad);
  const real_t v = p.trap_v_max_rad_per_s;
  const real_t a = p.trap_a_max_rad_per_s2;
  if (!(D > real_t(0)) || !(v > real_t(0)) || !(a > real_t(0))) return s;  // no move
  s.sign = p.trap_distance_rad < real_t(0) ? real_t(-1) : real_t(1);
  s.a = a;
  s.distance = D;
  if (D >= v * v / a) {
    s.v_peak = v;
    s.t_acc = v / a;
    s.t_cruise = (D - v * v / a) / v;
  } else {  // triangular: the limit speed is never reached
    s.t_acc = std::sqrt(D / a);
    s.v_peak = a * s.t_acc;
  }
  s.total = real_t(2) * s.t_acc + s.t_cruise;
  return s;
}

ReferenceSample trapezoid_at(const ReferenceParams& p, real_t t) noexcept {
  const TrapezoidShape s = trapezoid_shape(p);
  const real_t tau = t - p.trap_t0_s;
  if (s.distance == real_t(0) || tau < real_t(0)) return kZero;
  ReferenceSample r = kZero;
  if (tau < s.t_acc) {
    r = {real_t(0.5) * s.a * tau * tau, s.a * tau, s.a};
  } else if (tau < s.t_acc + s.t_cruise) {
    r = {real_t(0.5) * s.a * s.t_acc * s.t_acc + s.v_peak * (tau - s.t_acc), s.v_peak, real_t(0)};
  } else if (tau < s.total) {
    // Measured back from the end, so the final position is exactly the distance.
    const real_t left = s.total - tau;
    r = {s.distance - real_t(0.5) * s.a * left * left, s.a * left, -s.a};
  } else {
    r = {s.distance, real_t(0), real_t(0)};
  }
  return {s.sign * r.theta_rad, s.sign * r.omega_rad_per_s, s.sign * r.alpha_rad_per_s2};
}

ReferenceSample sinusoid_at(const ReferenceParams& p, real_t t) noexcept {
  if (t < real_t(0)) return kZero;
  const real_t w = kTwoPi * p.sin_frequency_Hz;
  const real_t s = std::sin(w * t);
  const real_t c = std::cos(w * t);
  const real_t B = p.sin_amplitude_rad;
  return {B * s, B * w * c, -B * w * w * s};
}

bool table_usable(const ReferenceTable* table) noexcept {
  return table != nullptr && table->count > 0 && table->t_s != nullptr && table->theta_rad != nullptr &&
         table->omega_rad_per_s != nullptr;
}

// Index i of the interval [t_i, t_i+1) holding t, for t_0 <= t < t_n-1 (count >= 2).
std::size_t find_interval(const ReferenceTable& tb, real_t t) noexcept {
  std::size_t lo = 0;
  std::size_t hi = tb.count - 1;  // invariant: t_s[lo] <= t < t_s[hi]
  while (hi - lo > 1) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (tb.t_s[mid] <= t)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

ReferenceSample table_at(const ReferenceTable* table, real_t t) noexcept {
  if (!table_usable(table)) return kZero;
  const ReferenceTable& tb = *table;
  const std::size_t n = tb.count;
  if (n == 1 || t < tb.t_s[0]) return {tb.theta_rad[0], real_t(0), real_t(0)};
  if (t >= tb.t_s[n - 1]) return {tb.theta_rad[n - 1], real_t(0), real_t(0)};
  const std::size_t i = find_interval(tb, t);
  const real_t h = tb.t_s[i + 1] - tb.t_s[i];
  const real_t s = (t - tb.t_s[i]) / h;
  const real_t y0 = tb.theta_rad[i];
  const real_t y1 = tb.theta_rad[i + 1];
  const real_t m0 = h * tb.omega_rad_per_s[i];  // slopes in units of theta per unit s
  const real_t m1 = h * tb.omega_rad_per_s[i + 1];
  const real_t s2 = s * s;
  const real_t s3 = s2 * s;
  // Cubic Hermite basis h00, h10, h01, h11 and their first and second derivatives in s.
  const real_t theta = (real_t(2) * s3 - real_t(3) * s2 + real_t(1)) * y0 + (s3 - real_t(2) * s2 + s) * m0 +
                       (real_t(3) * s2 - real_t(2) * s3) * y1 + (s3 - s2) * m1;
  const real_t d1 = (real_t(6) * s2 - real_t(6) * s) * (y0 - y1) +
                    (real_t(3) * s2 - real_t(4) * s + real_t(1)) * m0 + (real_t(3) * s2 - real_t(2) * s) * m1;
  const real_t d2 = (real_t(12) * s - real_t(6)) * (y0 - y1) + (real_t(6) * s - real_t(4)) * m0 +
                    (real_t(6) * s - real_t(2)) * m1;
  return {theta, d1 / h, d2 / (h * h)};
}

// max over s in [0, 1] of |d theta/ds| on one interval: the derivative is a quadratic in s.
real_t interval_peak_slope(real_t y0, real_t y1, real_t m0, real_t m1) noexcept {
  const real_t dy = y1 - y0;
  // d theta/ds = a s^2 + b s + c
  const real_t a = real_t(-6) * dy + real_t(3) * m0 + real_t(3) * m1;
  const real_t b = real_t(6) * dy - real_t(4) * m0 - real_t(2) * m1;
  const real_t c = m0;
  real_t peak = std::abs(m0) > std::abs(m1) ? std::abs(m0) : std::abs(m1);
  if (a != real_t(0)) {
    const real_t sv = -b / (real_t(2) * a);
    if (sv > real_t(0) && sv < real_t(1)) {
      const real_t v = std::abs((a * sv + b) * sv + c);
      if (v > peak) peak = v;
    }
  }
  return peak;
}

}  // namespace

const char* reference_kind_name(ReferenceKind kind) noexcept {
  const auto i = static_cast<std::size_t>(kind);
  return i < kReferenceKindCount ? kKindNames[i] : "?";
}

std::optional<ReferenceKind> parse_reference_kind(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kReferenceKindCount; ++i)
    if (name == kKindNames[i]) return static_cast<ReferenceKind>(i);
  return std::nullopt;
}

std::span<const FieldSpec<ReferenceParams, real_t>> reference_param_table() noexcept {
  return kReferenceTable;
}

ReferenceKind reference_kind(const ReferenceParams& p) noexcept {
  const real_t k = std::round(p.ref_kind);
  if (!(k >= real_t(0) && k < static_cast<real_t>(kReferenceKindCount))) return ReferenceKind::cos1;
  return static_cast<ReferenceKind>(static_cast<unsigned char>(k));
}

bool reference_table_valid(const ReferenceTable& table) noexcept {
  if (!table_usable(&table)) return false;
  for (std::size_t i = 0; i < table.count; ++i) {
    if (!std::isfinite(table.t_s[i]) || !std::isfinite(table.theta_rad[i]) ||
        !std::isfinite(table.omega_rad_per_s[i]))
      return false;
    if (table.alpha_rad_per_s2 != nullptr && !std::isfinite(table.alpha_rad_per_s2[i])) return false;
    if (i > 0 && !(table.t_s[i] > table.t_s[i - 1])) return false;
  }
  return true;
}

ReferenceSample reference_at(const ReferenceParams& p, const ReferenceTable* table, real_t t_s) noexcept {
  switch (reference_kind(p)) {
    case ReferenceKind::cos1:
      return cos1_at(p, t_s);
    case ReferenceKind::smooth:
      return smooth_at(p, t_s);
    case ReferenceKind::step:
      return t_s >= p.step_t0_s ? ReferenceSample{p.step_rad, real_t(0), real_t(0)} : kZero;
    case ReferenceKind::trapezoid:
      return trapezoid_at(p, t_s);
    case ReferenceKind::sinusoid:
      return sinusoid_at(p, t_s);
    case ReferenceKind::table:
      return table_at(table, t_s);
  }
  return kZero;
}

real_t reference_peak_speed_rad_per_s(const ReferenceParams& p, const ReferenceTable* table) noexcept {
  switch (reference_kind(p)) {
    case ReferenceKind::cos1:
      return p.cos_T_s > real_t(0) ? std::abs(p.cos_A_rad) * kTwoPi / p.cos_T_s : real_t(0);
    case ReferenceKind::smooth:  // 2A * max S' * 2/T, max S' = S'(1/2) = 30/16
      return p.cos_T_s > real_t(0) ? real_t(7.5) * std::abs(p.cos_A_rad) / p.cos_T_s : real_t(0);
    case ReferenceKind::step:
      return real_t(0);
    case ReferenceKind::trapezoid:
      return trapezoid_shape(p).v_peak;
    case ReferenceKind::sinusoid:
      return std::abs(p.sin_amplitude_rad) * kTwoPi * p.sin_frequency_Hz;
    case ReferenceKind::table: {
      if (!table_usable(table)) return real_t(0);
      real_t peak = real_t(0);
      for (std::size_t i = 0; i + 1 < table->count; ++i) {
        const real_t h = table->t_s[i + 1] - table->t_s[i];
        const real_t v =
            interval_peak_slope(table->theta_rad[i], table->theta_rad[i + 1], h * table->omega_rad_per_s[i],
                                h * table->omega_rad_per_s[i + 1]) /
            h;
        if (v > peak) peak = v;
      }
      return peak;
    }
  }
  return real_t(0);
}

real_t reference_motion_end_s(const ReferenceParams& p, const ReferenceTable* table) noexcept {
  switch (reference_kind(p)) {
    case ReferenceKind::cos1:
    case ReferenceKind::smooth:
      return p.cos_T_s;
    case ReferenceKind::step:
      return p.step_t0_s;
    case ReferenceKind::trapezoid:
      return p.trap_t0_s + trapezoid_shape(p).total;
    case ReferenceKind::sinusoid:
      return std::numeric_limits<real_t>::infinity();
    case ReferenceKind::table:
      return table_usable(table) ? table->t_s[table->count - 1] : real_t(0);
  }
  return real_t(0);
}

}  // namespace smc::control
