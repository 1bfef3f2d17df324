#pragma once
// Hard limits of a drive: fixed by the target at its start or build (smc-target's --limit-* flags,
// the firmware's constants), never a parameter the link can write. control::Drive enforces them in
// its output path, after every tunable gain and limit:
//   clamp: the current command vector |(i*_dse, i*_qse)| <= i_max_A (i*_dse first, i*_qse gets the
//          rest) and the stationary voltage command |v*_dqs| <= v_max_V (direction kept);
//   trip:  a measured stator current |i_dqs| > i_trip_A (overcurrent, checked every tick), a measured
//          |omega| > omega_max_rad_per_s (overspeed) or theta outside [theta_min_rad, theta_max_rad]
//          (travel_limit, both on position ticks), or more than max_run_ticks position ticks
//          (run_length). A trip zeroes the voltage command at once and for the rest of the run.
// The defaults are "no limit" (infinite): the desktop simulation keeps its results bit for bit.
// No heap, no exceptions.
#include <cstdint>
#include <limits>

#include "control/scalar.h"

namespace smc::control {

struct DriveLimits {
  real_t i_max_A = std::numeric_limits<real_t>::infinity();                 ///< current command vector bound
  real_t i_trip_A = std::numeric_limits<real_t>::infinity();                ///< measured current trip
  real_t v_max_V = std::numeric_limits<real_t>::infinity();                 ///< voltage command vector bound
  real_t omega_max_rad_per_s = std::numeric_limits<real_t>::infinity();     ///< measured speed trip
  real_t theta_min_rad = -std::numeric_limits<real_t>::infinity();          ///< travel: below trips
  real_t theta_max_rad = std::numeric_limits<real_t>::infinity();           ///< travel: above trips
  std::uint64_t max_run_ticks = std::numeric_limits<std::uint64_t>::max();  ///< position ticks
};

/// Why a drive stopped producing output (none: it runs).
enum class DriveTrip : std::uint8_t { none, watchdog, overcurrent, overspeed, travel_limit, run_length };

/// "" when `l` is usable, else what is wrong (a bound not positive, NaN, or an empty travel range).
const char* check_limits(const DriveLimits& l) noexcept;

}  // namespace smc::control
