#pragma once
// Position reference generators (spec section 6): theta*, omega* = d theta*/dt, alpha* = d omega*/dt.
//
// Input: ReferenceParams, an optional ReferenceTable (kind `table` only) and the time t [s].
// Output: ReferenceSample {theta_rad, omega_rad_per_s, alpha_rad_per_s2}, exact derivatives of one
// another wherever theta is smooth. Kinds:
//   cos1      theta = A (1 - cos(2 pi t/T)), omega = A (2 pi/T) sin(.), alpha = A (2 pi/T)^2 cos(.) for
//             0 <= t <= T, all zero outside (alpha jumps at 0 and T). Peak speed A 2 pi/T (12.08 rad/s
//             for the paper's A = 2.5 rad, T = 1.3 s), reversal at T/2. The paper scenario default.
//   smooth    the same out-and-back 0 -> 2A (at T/2) -> 0 (at T) with theta = 2A S(u), S(u) = 6u^5 -
//             15u^4 + 10u^3, u = 2t/T on the way out and 2 - 2t/T on the way back: zero speed AND
//             acceleration at 0, T/2, T. Peak speed 7.5 A/T (14.42 rad/s for the defaults) at T/4 and
//             3T/4; peak acceleration 80 A/(sqrt(3) T^2) (68.3 rad/s^2).
//   step      theta = step_rad for t >= t0, 0 before; omega = alpha = 0 (an ideal step).
//   trapezoid move by D from t0 with |omega| <= v_max, |alpha| <= a_max: accelerate for t_a = v_max/a_max,
//             cruise for (|D| - v_max^2/a_max)/v_max, decelerate; triangular (t_a = sqrt(|D|/a_max),
//             peak a_max t_a) when |D| < v_max^2/a_max. Piecewise-quadratic theta, exact.
//   sinusoid  theta = B sin(2 pi f t), omega = B 2 pi f cos(.), alpha = -B (2 pi f)^2 sin(.) for t >= 0,
//             all zero before (omega jumps at 0).
//   table     a user table of nodes (t_i, theta_i, omega_i): per interval the cubic Hermite
//             interpolant of (theta, omega), theta(t_i) = theta_i, theta'(t_i) = omega_i; omega and
//             alpha are its first and second derivatives, so the three stay consistent (alpha is
//             piecewise linear and may jump at nodes; at a node the interval to its right is used).
//             Outside [t_0, t_n-1] the reference holds: theta = first / last theta, omega = alpha = 0.
//             The table's alpha column is not used for evaluation (the desktop parser checks it).
// No heap, no exceptions; O(log n) per table sample (binary search).
#include <cstddef>
#include <optional>
#include <span>
#include <string_view>

#include "control/param_spec.h"
#include "control/scalar.h"

namespace smc::control {

enum class ReferenceKind : unsigned char { cos1, smooth, step, trapezoid, sinusoid, table };
inline constexpr std::size_t kReferenceKindCount = 6;

/// The kinds' names, indexed by the enum: row ref_kind is an enumeration of these.
inline constexpr const char* kReferenceKindNameList[kReferenceKindCount] = {"cos1",      "smooth",   "step",
                                                                            "trapezoid", "sinusoid", "table"};
inline constexpr ParamNames kReferenceKindNames{kReferenceKindNameList, kReferenceKindCount};

/// "cos1", "smooth", "step", "trapezoid", "sinusoid", "table" ("?" for an invalid value).
const char* reference_kind_name(ReferenceKind kind) noexcept;
/// The kind of that name (exact, lower case); nullopt if none.
std::optional<ReferenceKind> parse_reference_kind(std::string_view name) noexcept;

// X(field, symbol, unit, default, min, max, min_inclusive, max_inclusive, integer, help)
#define SMC_REFERENCE_PARAMS(X)                                                                           \
  X(ref_kind, "ref", "-", 0.0, 0.0, 5.0, true, true, kReferenceKindNames,                                 \
    "Reference kind: 0 cos1, 1 smooth, 2 step, 3 trapezoid, 4 sinusoid, 5 table")                         \
  X(cos_A_rad, "A", "rad", 2.5, -1e3, 1e3, true, true, false,                                             \
    "cos1/smooth half travel: theta goes 0 -> 2A -> 0 (spec section 6)")                                  \
  X(cos_T_s, "T", "s", 1.3, 0.0, 1e3, false, true, false,                                                 \
    "cos1/smooth duration of the out-and-back move; reversal at T/2 (spec section 6)")                    \
  X(step_rad, "step", "rad", 1.0, -1e3, 1e3, true, true, false, "Step height")                            \
  X(step_t0_s, "t_step", "s", 0.0, 0.0, 1e3, true, true, false, "Step time")                              \
  X(trap_distance_rad, "D", "rad", 5.0, -1e4, 1e4, true, true, false, "Trapezoid move distance (signed)") \
  X(trap_v_max_rad_per_s, "v_max", "rad/s", 12.0, 0.0, 1e4, false, true, false, "Trapezoid speed limit")  \
  X(trap_a_max_rad_per_s2, "a_max", "rad/s^2", 60.0, 0.0, 1e6, false, true, false,                        \
    "Trapezoid acceleration limit")                                                                       \
  X(trap_t0_s, "t_trap", "s", 0.0, 0.0, 1e3, true, true, false, "Trapezoid start time")                   \
  X(sin_amplitude_rad, "B", "rad", 1.0, -1e3, 1e3, true, true, false, "Sinusoid amplitude")               \
  X(sin_frequency_Hz, "f_ref", "Hz", 1.0, 0.0, 1e3, false, true, false, "Sinusoid frequency")

#define SMC_DECLARE_REFERENCE_FIELD(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) \
  real_t name = static_cast<real_t>(def);
struct ReferenceParams {
  SMC_REFERENCE_PARAMS(SMC_DECLARE_REFERENCE_FIELD)
};

/// The reference table, in declaration order.
std::span<const FieldSpec<ReferenceParams, real_t>> reference_param_table() noexcept;

/// ref_kind as an enum (rounded; out of range falls back to cos1).
ReferenceKind reference_kind(const ReferenceParams& p) noexcept;

struct ReferenceSample {
  real_t theta_rad;
  real_t omega_rad_per_s;
  real_t alpha_rad_per_s2;
};

/// A non-owning view of a table: `count` nodes with strictly increasing t_s. t_s, theta_rad and
/// omega_rad_per_s must be valid for `count` elements; alpha_rad_per_s2 may be null (unused here).
struct ReferenceTable {
  const real_t* t_s = nullptr;
  const real_t* theta_rad = nullptr;
  const real_t* omega_rad_per_s = nullptr;
  const real_t* alpha_rad_per_s2 = nullptr;
  std::size_t count = 0;
};

/// true when the pointers are set, count >= 1, every value is finite and t_s strictly increases.
bool reference_table_valid(const ReferenceTable& table) noexcept;

/// The reference at time t_s. Kind `table` with a null or empty table gives the zero sample.
ReferenceSample reference_at(const ReferenceParams& p, const ReferenceTable* table, real_t t_s) noexcept;

/// The largest |omega| the reference reaches (exact; for a table, the maximum of the interpolant's
/// derivative). 0 for a step (an ideal step has no speed reference).
real_t reference_peak_speed_rad_per_s(const ReferenceParams& p, const ReferenceTable* table) noexcept;

/// The time from which the reference stays constant (cos1/smooth: T, step: t0, trapezoid: end of the
/// move, table: last node); +inf for a sinusoid.
real_t reference_motion_end_s(const ReferenceParams& p, const ReferenceTable* table) noexcept;

}  // namespace smc::control
