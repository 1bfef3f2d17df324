#pragma once
// A user reference table (kind `table` of control/reference.h), parsed from CSV text and owned here;
// control::ReferenceTable is the non-owning view the target-side evaluator reads.
//
// Input: CSV text, one node per line: t [s], theta [rad], optionally omega [rad/s], optionally
//   alpha [rad/s^2] (omega must be present for alpha). Fields are separated by ',' (or ';', or blanks
//   when a line has neither); '#' starts a comment; blank lines are skipped; the first non-comment line
//   may be a header (its first field is not a number) and then fixes the column count. At least 2 rows,
//   strictly increasing t with steps of at least kTableMinStep_s, finite numbers within the kTableMax*
//   bounds below (derived columns too).
// Output: the table, or an error message naming the line ("line 7: ...").
// Derived columns:
//   omega missing: monotone-safe finite differences: the second-order three-point slope, 0 at local
//     extrema of the data, limited to 3x the smaller neighbouring secant (Hyman's filter; inside the
//     Fritsch-Carlson monotonicity region), ends by the non-centred three-point formula limited alike,
//     so the Hermite interpolant never overshoots the data (no overshoot of a position step).
//   alpha missing: the second derivative of the Hermite interpolant of (theta, omega), which is what
//     control::reference_at() evaluates, averaged from both sides at interior nodes.
// Consistency of given columns (per interval [t_i, t_i+1], h = t_i+1 - t_i): by the mean-value theorem
//   theta_i+1 - theta_i must lie in [h min(omega_i, omega_i+1), h max(omega_i, omega_i+1)] (exact for an
//   omega monotone over the interval, and it contains the trapezoid-rule value h (omega_i + omega_i+1)/2),
//   widened by kTableRelTol of the interval's motion h max(|omega_i|, |omega_i+1|, |increment/h|) plus
//   kTableRangeTol of the table's total theta range. alpha is checked against omega the same way. The
//   first interval that fails is refused, naming the line of its second row.
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "control/reference.h"

namespace smc::model {

inline constexpr double kTableRelTol = 0.1;     ///< of the interval's own motion
inline constexpr double kTableRangeTol = 1e-3;  ///< of the whole table's range of theta (omega)

// Bounds on what a table may hold, given or derived, so that no table can reach the controller with
// values that overflow (theta = 1e308 gave NaN in every row; a step of 1e-300 s gave omega = 1e300).
// theta and omega match the built-in references' widest ranges (trapezoid D, v_max); alpha allows a
// position step of 1 rad over 0.25 ms; the shortest step is far below any controller period.
inline constexpr double kTableMaxAbsTime_s = 1e4;
inline constexpr double kTableMinStep_s = 1e-6;
inline constexpr double kTableMaxAbsTheta_rad = 1e4;
inline constexpr double kTableMaxAbsOmega_rad_per_s = 1e4;
inline constexpr double kTableMaxAbsAlpha_rad_per_s2 = 1e8;

struct OwnedReferenceTable {
  std::vector<double> t;       ///< [s], strictly increasing
  std::vector<double> theta;   ///< [rad]
  std::vector<double> omega;   ///< [rad/s]
  std::vector<double> alpha;   ///< [rad/s^2]
  bool omega_derived = false;  ///< omega was not in the file (monotone-safe slopes)
  bool alpha_derived = false;  ///< alpha was not in the file (from the Hermite interpolant)

  /// A view into this table's storage; valid while the table lives and is not modified.
  control::ReferenceTable view() const;
};

/// Parses a CSV reference table (see above). Never throws.
std::variant<OwnedReferenceTable, std::string> parse_reference_table_csv(std::string_view text);

}  // namespace smc::model
