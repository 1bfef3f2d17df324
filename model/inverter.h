#pragma once
// Two-level three-phase voltage-source inverter (spec section 6), two fidelities.
//
// Input: a stationary-frame voltage reference v* = (v_ds, v_qs) [V, amplitude-invariant, phase peak],
//   the DC link V_dc [V] and, for the PWM model, the phase currents at the start of the period [A].
// Average model: the applied vector is v* limited to the circle |v| <= V_dc/sqrt(3) (direction kept).
// Period-average model (mode pwm-average): the PWM model's mean over a period, held over it so the
//   exact stepper integrates it: the modulation and duty clamping as below, and each leg's duty
//   less t_d f_pwm sat(i_x / i_td) (the dead time's mean drop, V_dc t_d f_pwm against the phase
//   current, proportional below i_td where the ripple makes its sign change gradually; i_td = 0: a
//   sign; a leg clamped at 0 or 1 does not switch and keeps its duty, and the drop fades out linearly
//   over the last t_d f_pwm of duty before the clamp, where the switching model drops it at once),
//   v_xN = V_dc (d_x - mean d), v = clarke(v_N). It keeps the dead time's effect - which a model
//   without it takes for stator resistance - at the average model's cost, without RK4 through every
//   segment, and continuous in the currents and the reference (an output-error fit needs that).
// PWM model, one period T = 1/f_pwm of a centre-aligned triangle carrier with regular sampling:
//   v_x* = inverse_clarke(v*);  SVPWM adds v_0 = -(max v_x* + min v_x*)/2 to every phase;
//   d_x = clamp(0.5 + v_x*/V_dc, 0, 1);  leg x high during [T(1 - d_x)/2, T(1 + d_x)/2];
//   dead time t_d: i_x > 0 delays the rising edge, i_x < 0 the falling edge (clamped to the period);
//   v_xN = V_dc (S_x - (S_a + S_b + S_c)/3),  (v_ds, v_qs) = clarke(v_aN, v_bN, v_cN).
// Output: at most 7 constant-voltage segments covering [0, T] (no heap), and their period average.
#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "control/drive_params.h"  // kPhaseOrderNames
#include "control/transforms.h"
#include "model/param_table.h"
#include "model/plant_params.h"  // SMC_DECLARE_FIELD, shared by every parameter table

namespace smc::model {

enum class InverterMode { average = 0, pwm = 1, pwm_average = 2 };
enum class Modulation { sinusoidal = 0, space_vector = 1 };
inline constexpr const char* kInverterModeNameList[] = {"average", "pwm", "pwm-average"};
inline constexpr control::ParamNames kInverterModeNames{kInverterModeNameList, 3};
inline constexpr const char* kModulationNameList[] = {"sinusoidal", "space-vector"};
inline constexpr control::ParamNames kModulationNames{kModulationNameList, 2};

// X(field, symbol, unit, default, min, max, min_inclusive, max_inclusive, integer, help)
#define SMC_INVERTER_PARAMS(X)                                                                         \
  X(V_dc_V, "Vdc", "V", 300.0, 0.0, 1e4, false, true, false,                                           \
    "DC-link voltage (spec 6, judgement 10); the linear range ends at Vdc/sqrt(3)")                    \
  X(mode, "inverter mode", "-", 0.0, 0.0, 2.0, true, true, kInverterModeNames,                         \
    "0: average model (the paper scenario), 1: switching PWM with dead time, 2: the PWM period's "     \
    "average (dead-time drop included) held over the period")                                          \
  X(modulation, "modulation", "-", 1.0, 0.0, 1.0, true, true, kModulationNames,                        \
    "PWM modes. 0: sinusoidal (linear to Vdc/2), 1: space vector by min-max injection (to Vdc/sqrt3)") \
  X(f_pwm_Hz, "fpwm", "Hz", 10000.0, 100.0, 1e6, true, true, false,                                    \
    "Carrier frequency; one regular-sampled period per current-loop tick at the 10 kHz default")       \
  X(dead_time_s, "td", "s", 2e-6, 0.0, 50e-6, true, true, false,                                       \
    "PWM modes. Blanking time of each leg; must be below half the carrier period")                     \
  X(dead_time_band_A, "i_td", "A", 0.2, 0.0, 1e3, true, true, false,                                   \
    "pwm-average only. Below this current the dead-time drop is proportional to it (the ripple makes " \
    "its sign change gradually); 0: a sign")                                                           \
  X(motor_phase_order, "wiring", "-", 0.0, 0.0, 1.0, true, true, control::kPhaseOrderNames,            \
    "Motor terminals on the outputs a, b, c: 0 abc; 1 acb (two phases swapped: the field turns back)")

struct InverterParams {
  SMC_INVERTER_PARAMS(SMC_DECLARE_FIELD)
};

/// The inverter table, in declaration order.
std::span<const FieldSpec<InverterParams>> inverter_param_table();

/// Checks across fields (single-field ranges come from the table): dead time below T/2.
std::vector<std::string> validate_inverter(const InverterParams& p);

inline InverterMode inverter_mode(const InverterParams& p) {
  return control::param_enum(p.mode, InverterMode::average);
}
inline Modulation modulation(const InverterParams& p) {
  return control::param_enum(p.modulation, Modulation::space_vector);
}

/// Largest reference magnitude the modulation reproduces without clipping [V].
double linear_limit_V(Modulation m, double V_dc_V) noexcept;

struct AverageOut {
  control::DQ<double> v_V;  ///< applied stationary-frame vector
  bool saturated;           ///< the reference was outside the circle and has been scaled
};

/// Average model: v* limited to |v| <= V_dc/sqrt(3) (the SVPWM linear range), direction kept.
AverageOut average_inverter(const control::DQ<double>& v_ref_V, double V_dc_V) noexcept;

/// The same with the limit given, limit_V = linear_limit_V(Modulation::space_vector, V_dc_V) (a caller
/// that applies it every tick forms it once).
inline AverageOut average_inverter_within(const control::DQ<double>& v_ref_V, double limit_V) noexcept {
  // Squared magnitudes: no sqrt (or hypot) on the common, unclipped path of every tick.
  const double mag2 = v_ref_V.d * v_ref_V.d + v_ref_V.q * v_ref_V.q;
  // Rounding tolerance: a reference computed on the circle must not be reported as clipped.
  if (mag2 <= limit_V * limit_V * (1.0 + 2e-12)) [[likely]]
    return {v_ref_V, false};
  const double k = limit_V / std::sqrt(mag2);
  return {{k * v_ref_V.d, k * v_ref_V.q}, true};
}

struct PwmSegment {
  double t_end_s;  ///< end of the segment, measured from the start of the period
  double v_ds_V;
  double v_qs_V;
};

inline constexpr std::size_t kMaxPwmSegments = 7;  ///< 6 edges split a period into at most 7 parts

struct PwmPeriod {
  double period_s = 0.0;
  std::array<double, 3> duty{};  ///< commanded duties after clamping, before dead time (a, b, c)
  bool saturated = false;        ///< some duty was clamped: the reference is outside the linear range
  std::size_t count = 0;         ///< used entries of segments; segments[count-1].t_end_s == period_s
  std::array<PwmSegment, kMaxPwmSegments> segments{};

  std::span<const PwmSegment> used() const { return {segments.data(), count}; }
};

/// One carrier period for reference v_ref_V with phase currents i_abc_A (only their signs matter;
/// a zero current leaves that leg's edges where the carrier puts them).
PwmPeriod pwm_period(const InverterParams& p, const control::DQ<double>& v_ref_V,
                     const control::ABC<double>& i_abc_A) noexcept;

/// The period-average model (header comment); saturated as pwm_period() says it.
AverageOut pwm_average_inverter(const InverterParams& p, const control::DQ<double>& v_ref_V,
                                const control::ABC<double>& i_abc_A) noexcept;

/// Time average of the segments over the period [V].
control::DQ<double> period_average(const PwmPeriod& period) noexcept;

}  // namespace smc::model
