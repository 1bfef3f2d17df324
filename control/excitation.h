#pragma once
// The frequency-response excitation of a drive (issue 13): a test signal d(t) added to i*_qse, the
// position controller's output, on each position tick, before the watchdog's ramp and the hard current
// limit (which still apply). i*_qse is both the current loop's reference and the mechanical loop's
// input, so one injection point serves both measurements (model/freq_response.h):
//   current loop  T = i_qse / i*_qse (the response of the current loop to its reference);
//   speed loop    the loop broken at i*_qse: u = i*_qse - d (the controller's output), L = -u / i*_qse.
// `loop` says which one the run is for (the analysis' default); the drive injects the same way.
//
// Inputs per position tick: the drive's time t [s] and the position-tick period T_pos [s].
// Output: d [A]. Let m = round((t - start_s) / T_pos), the position ticks since the start, and
// M = round(sweep_s / T_pos); d = 0 outside 0 <= m < M, else with tau = m T_pos:
//   chirp  d = A sin(phi(tau)), phi = 2 pi f0 (e^{k tau} - 1) / k, k = ln(f1 / f0) / sweep_s: a
//          logarithmic sweep, the instantaneous frequency f0 e^{k tau} going from f0 to f1 over sweep_s;
//   prbs   d = +A or -A by the lowest bit of a maximal-length Galois LFSR of `prbs_order` bits (period
//          2^order - 1 bits, every state but zero), started at all ones and stepped once every
//          prbs_bit_ticks position ticks: a flat spectrum up to about 0.44 / (bit_ticks T_pos).
// Since m is rounded from t, the host evaluates the same d at a sample's time (model/freq_response.h)
// and gets the drive's value, with no channel of its own in the telemetry.
// No heap, no exceptions: the state is ExciteState, the parameters a table like every parameter set.
#include <cstdint>
#include <span>

#include "control/param_spec.h"
#include "control/scalar.h"

namespace smc::control {

enum class ExciteSignal : unsigned char { off = 0, chirp = 1, prbs = 2 };
inline constexpr const char* kExciteSignalNameList[] = {"off", "chirp", "prbs"};
inline constexpr ParamNames kExciteSignalNames{kExciteSignalNameList, 3};
enum class ExciteLoop : unsigned char { current = 0, speed = 1 };
inline constexpr const char* kExciteLoopNameList[] = {"current", "speed"};
inline constexpr ParamNames kExciteLoopNames{kExciteLoopNameList, 2};

inline constexpr int kPrbsMinOrder = 2;
inline constexpr int kPrbsMaxOrder = 20;

// X(field, symbol, unit, default, min, max, min_inclusive, max_inclusive, integer, help)
#define SMC_EXCITE_PARAMS(X)                                                                          \
  X(signal, "signal", "-", 0.0, 0.0, 2.0, true, true, kExciteSignalNames,                             \
    "Excitation added to i*_qse: 0 off (a normal run), 1 chirp (log sweep f0..f1), 2 prbs")           \
  X(loop, "loop", "-", 0.0, 0.0, 1.0, true, true, kExciteLoopNames,                                   \
    "The loop the run measures: 0 current (i_qse / i*_qse), 1 speed (the loop broken at i*_qse)")     \
  X(amplitude_A, "A_ex", "A", 0.5, 0.0, 20.0, false, true, false,                                     \
    "Excitation amplitude: the chirp's peak, the PRBS level +-A")                                     \
  X(start_s, "t_ex", "s", 0.1, 0.0, 600.0, true, true, false,                                         \
    "Time of the run at which the excitation starts (after the flux and the reference have settled)") \
  X(sweep_s, "T_ex", "s", 1.6, 0.0, 600.0, false, true, false,                                        \
    "Length of the excitation: the chirp's sweep time, the PRBS's run time")                          \
  X(f0_Hz, "f0", "Hz", 5.0, 0.0, 1e5, false, true, false, "chirp: start frequency")                   \
  X(f1_Hz, "f1", "Hz", 2000.0, 0.0, 1e5, false, true, false,                                          \
    "chirp: end frequency (above f0, below half the position-tick rate)")                             \
  X(prbs_order, "n_prbs", "-", 10.0, 2.0, 20.0, true, true, true,                                     \
    "prbs: LFSR length in bits; the sequence repeats every 2^n - 1 bits")                             \
  X(prbs_bit_ticks, "N_bit", "-", 1.0, 1.0, 10000.0, true, true, true,                                \
    "prbs: position ticks per bit (the spectrum is flat up to about 0.44 / (N_bit T_pos))")

#define SMC_EXCITE_FIELD(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) real_t name = real_t(def);
struct ExciteParams {
  SMC_EXCITE_PARAMS(SMC_EXCITE_FIELD)
};
#undef SMC_EXCITE_FIELD

std::span<const FieldSpec<ExciteParams, real_t>> excite_param_table();

inline ExciteSignal excite_signal(const ExciteParams& p) noexcept {
  return param_enum(p.signal, ExciteSignal::off);
}
inline ExciteLoop excite_loop(const ExciteParams& p) noexcept {
  return param_enum(p.loop, ExciteLoop::current);
}

/// What the rows' ranges cannot say: "" when the parameters can run at the position-tick period T_pos,
/// else why not (f1 <= f0, f1 at or above half the tick rate, a sweep shorter than two ticks).
const char* check_excite(const ExciteParams& p, real_t T_pos_s) noexcept;

struct ExciteState {
  std::uint32_t lfsr = 0;  ///< 0: not started (the first active tick loads all ones)
  std::uint32_t bit = 0;   ///< the bit the register holds
};

/// The Galois feedback mask of a maximal-length LFSR of `order` bits (kPrbsMinOrder..kPrbsMaxOrder).
std::uint32_t prbs_mask(int order) noexcept;

/// d [A] at the drive's time t_s (see above). Calls must come with non-decreasing t (a drive's ticks,
/// or a host's samples in time order); a fresh ExciteState{} starts a run.
real_t excitation_at(const ExciteParams& p, ExciteState& s, real_t t_s, real_t T_pos_s) noexcept;

}  // namespace smc::control
