#include "model/inverter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace smc::model {

#define SMC_INVERTER_ROW(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) \
  {SMC_PARAM_SPEC(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help), &InverterParams::name},

namespace {
const FieldSpec<InverterParams> kInverterTable[] = {SMC_INVERTER_PARAMS(SMC_INVERTER_ROW)};

const double kSqrt3 = std::sqrt(3.0);

struct LegEdges {
  double rise_s;  ///< leg goes high
  double fall_s;  ///< leg goes low; rise_s == fall_s means no pulse
};

// Dead time only moves edges that really switch inside the period: at d = 0 or d = 1 the leg does
// not switch at all, so there is nothing to blank.
LegEdges leg_edges(double duty, double T_s, double t_d_s, double i_A) {
  LegEdges e{0.5 * T_s * (1.0 - duty), 0.5 * T_s * (1.0 + duty)};
  const bool rises_inside = e.rise_s > 0.0 && e.rise_s < e.fall_s;
  const bool falls_inside = e.fall_s < T_s && e.rise_s < e.fall_s;
  // i > 0 flows through the lower diode while both switches are off, so the leg stays low until
  // the upper switch closes t_d late; a pulse shorter than t_d vanishes.
  if (i_A > 0.0 && rises_inside) e.rise_s = std::min(e.rise_s + t_d_s, e.fall_s);
  // i < 0 flows through the upper diode: the leg stays high until the lower switch closes.
  if (i_A < 0.0 && falls_inside) e.fall_s = std::min(e.fall_s + t_d_s, T_s);
  return e;
}

}  // namespace

std::span<const FieldSpec<InverterParams>> inverter_param_table() {
  return kInverterTable;
}

std::vector<std::string> validate_inverter(const InverterParams& p) {
  std::vector<std::string> errors = validate_params(inverter_param_table(), p);
  if (errors.empty() && p.dead_time_s >= 0.5 / p.f_pwm_Hz) {
    char msg[200];
    std::snprintf(msg, sizeof msg,
                  "dead_time_s (td) = %g s must be below half the carrier period 1/(2 fpwm) = %g s",
                  p.dead_time_s, 0.5 / p.f_pwm_Hz);
    errors.emplace_back(msg);
  }
  return errors;
}

double linear_limit_V(Modulation m, double V_dc_V) noexcept {
  return m == Modulation::space_vector ? V_dc_V / kSqrt3 : 0.5 * V_dc_V;
}

AverageOut average_inverter(const control::DQ<double>& v_ref_V, double V_dc_V) noexcept {
  return average_inverter_within(v_ref_V, linear_limit_V(Modulation::space_vector, V_dc_V));
}

namespace {

// The phase references the carrier compares against [V].
std::array<double, 3> phase_references(const InverterParams& p, const control::DQ<double>& v_ref_V) noexcept {
  const auto ref = control::inverse_clarke(v_ref_V);
  std::array<double, 3> v_x{ref.a, ref.b, ref.c};
  if (modulation(p) == Modulation::space_vector) {
    // Min-max injection centres the three references in the carrier, which is what makes the
    // linear range reach V_dc/sqrt(3) and reproduces the symmetric space-vector sequence.
    const auto [lo, hi] = std::minmax({v_x[0], v_x[1], v_x[2]});
    const double v0 = -0.5 * (lo + hi);
    for (double& v : v_x) v += v0;
  }
  return v_x;
}

// A tolerance keeps the exact linear-range boundary from being called saturated by rounding.
bool duty_clipped(double d) noexcept {
  return d < -1e-12 || d > 1.0 + 1e-12;
}

}  // namespace

AverageOut pwm_average_inverter(const InverterParams& p, const control::DQ<double>& v_ref_V,
                                const control::ABC<double>& i_abc_A) noexcept {
  const std::array<double, 3> v_x = phase_references(p, v_ref_V);
  const std::array<double, 3> i_x{i_abc_A.a, i_abc_A.b, i_abc_A.c};
  const double loss = p.dead_time_s * p.f_pwm_Hz;  // duty lost to the dead time at full current
  const double band = p.dead_time_band_A;
  std::array<double, 3> d{};
  bool saturated = false;
  for (std::size_t k = 0; k < 3; ++k) {
    const double commanded = 0.5 + v_x[k] / p.V_dc_V;
    saturated = saturated || duty_clipped(commanded);
    const double sign = band > 0.0 ? std::clamp(i_x[k] / band, -1.0, 1.0)
                                   : (i_x[k] > 0.0 ? 1.0 : (i_x[k] < 0.0 ? -1.0 : 0.0));
    // A leg clamped at 0 or 1 does not switch, so the dead time leaves it (as in pwm_period()). The
    // switching model drops the whole loss at once there; this model fades it out over the last
    // `loss` of duty before the clamp, so that the applied voltage stays continuous in the reference
    // (a jump of V_dc t_d f_pwm = 6 V at the voltage limit gives a fit's finite differences
    // derivatives of the jump over the step, which swamp every other sensitivity).
    const double clamped = std::clamp(commanded, 0.0, 1.0);
    const double fade = loss > 0.0 ? std::min({1.0, clamped / loss, (1.0 - clamped) / loss}) : 0.0;
    d[k] = std::clamp(clamped - loss * sign * fade, 0.0, 1.0);
  }
  const double mean = (d[0] + d[1] + d[2]) / 3.0;
  const auto v = control::clarke(
      control::ABC<double>{p.V_dc_V * (d[0] - mean), p.V_dc_V * (d[1] - mean), p.V_dc_V * (d[2] - mean)});
  return {v, saturated};
}

PwmPeriod pwm_period(const InverterParams& p, const control::DQ<double>& v_ref_V,
                     const control::ABC<double>& i_abc_A) noexcept {
  PwmPeriod out;
  const double T = 1.0 / p.f_pwm_Hz;
  const double V_dc = p.V_dc_V;
  out.period_s = T;

  const std::array<double, 3> v_x = phase_references(p, v_ref_V);
  const std::array<double, 3> i_x{i_abc_A.a, i_abc_A.b, i_abc_A.c};
  std::array<LegEdges, 3> legs{};
  for (std::size_t k = 0; k < 3; ++k) {
    const double d = 0.5 + v_x[k] / V_dc;
    out.duty[k] = std::clamp(d, 0.0, 1.0);
    if (duty_clipped(d)) out.saturated = true;
    legs[k] = leg_edges(out.duty[k], T, p.dead_time_s, i_x[k]);
  }

  // Segment boundaries: the six edges, sorted; each gap between distinct boundaries is one segment.
  std::array<double, 7> cuts{};
  for (std::size_t k = 0; k < 3; ++k) {
    cuts[2 * k] = legs[k].rise_s;
    cuts[2 * k + 1] = legs[k].fall_s;
  }
  cuts[6] = T;
  std::sort(cuts.begin(), cuts.end());
  double t0 = 0.0;
  for (const double t1 : cuts) {
    if (t1 <= t0) continue;
    const double mid = 0.5 * (t0 + t1);
    std::array<double, 3> s{};
    for (std::size_t k = 0; k < 3; ++k) s[k] = (mid >= legs[k].rise_s && mid < legs[k].fall_s) ? 1.0 : 0.0;
    const double common = (s[0] + s[1] + s[2]) / 3.0;
    const control::ABC<double> v_N{V_dc * (s[0] - common), V_dc * (s[1] - common), V_dc * (s[2] - common)};
    const auto v = control::clarke(v_N);
    out.segments[out.count++] = {t1, v.d, v.q};
    t0 = t1;
  }
  return out;
}

control::DQ<double> period_average(const PwmPeriod& period) noexcept {
  control::DQ<double> sum{0.0, 0.0};
  double t0 = 0.0;
  for (const auto& seg : period.used()) {
    const double dt = seg.t_end_s - t0;
    sum.d += dt * seg.v_ds_V;
    sum.q += dt * seg.v_qs_V;
    t0 = seg.t_end_s;
  }
  if (period.period_s <= 0.0) return sum;
  return {sum.d / period.period_s, sum.q / period.period_s};
}

}  // namespace smc::model
