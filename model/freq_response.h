#pragma once
// Frequency response of the current and speed loops from a run's samples (the simulator's or a
// recording's), with the excitation d of control/excitation.h evaluated at the samples' times (the
// same code as the drive's: no telemetry channel needed).
//
// Estimator (frequency_response()): Welch's averaged periodograms - segments of `segment` samples,
// half overlapping, each with its mean removed and the window of model/spectrum.h applied, FFT by
// model::fft_radix2 - give the auto-spectrum S_dd and the cross-spectra S_dy of the input d with each
// measured signal y. The H1 estimate of d -> y is H = S_dy / S_dd and its coherence
// gamma^2 = |S_dy|^2 / (S_dd S_yy) (1: y is linear in d; less: noise, nonlinearity, leakage). With
// r = i*_qse (the current loop's reference, which holds d: r = u + d, u the position controller's
// output):
//   current loop  T = H_{d,i_qse} / H_{d,r}   (i_qse / i*_qse),   L = T / (1 - T)   (unity feedback);
//   speed loop    the loop broken at the injection: S = H_{d,r} (the input sensitivity r / d),
//                 L = -u / r = 1 / S - 1,   T = L / (1 + L) = 1 - S,
//                 and G = H_{d,omega} / H_{d,r}, the speed per A of i*_qse (current loop and mechanics).
// The estimates' coherence is the smaller of the two pairs they are built from. A point is coherent
// when that coherence is at least min_coherence and its frequency lies in the band of the excitation
// (chirp: f0..f1; PRBS: up to 0.44 / bit time, where its spectrum is 3 dB down). Read-outs from the
// coherent points only, linearly interpolated between neighbouring bins:
//   bandwidth       the first frequency at which |T| falls below -3 dB (1/sqrt 2);
//   phase margin    180 deg + arg L at the first gain crossover (|L| falls through 0 dB);
//   gain margin     -|L| [dB] at the first phase crossover (the unwrapped arg L falls through -180 deg).
#include <complex>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "control/excitation.h"
#include "model/sample.h"
#include "model/scenario.h"
#include "model/spectrum.h"

namespace smc::model {

/// The shortest Welch segment [samples] (32 bins: fewer cannot place a bandwidth or a crossover).
inline constexpr std::size_t kMinFreqResponseSegment = 64;

struct FreqResponseOptions {
  std::size_t segment = 0;  ///< samples per Welch segment (0: a power of two near a quarter of the data)
  Window window = Window::hann;
  double min_coherence = 0.8;
  double from_s =
      -std::numeric_limits<double>::infinity();  ///< analysed time range (within the excitation's)
  double to_s = std::numeric_limits<double>::infinity();
};

/// A read-out: found = false when the coherent points do not cross the level.
struct Crossing {
  bool found = false;
  double f_Hz = 0;
  double value = 0;  ///< the margin [dB or deg]; for the bandwidth, |T| there [dB] (-3)
};

struct FreqResponse {
  control::ExciteLoop loop = control::ExciteLoop::current;
  std::vector<double> f_Hz;                ///< bins 1 .. segment/2 (k fs / segment)
  std::vector<std::complex<double>> T, L;  ///< closed loop, loop gain
  std::vector<std::complex<double>> G;     ///< speed loop: omega / i*_qse [rad/s per A]; current: T
  std::vector<double> coherence;
  std::vector<char> coherent;  ///< 1: the point is used (coherence and band)
  double fs_Hz = 0, resolution_Hz = 0;
  std::size_t segment = 0, segments = 0, n_samples = 0;
  double t_first_s = 0, t_last_s = 0;
  double band_lo_Hz = 0, band_hi_Hz = 0;
  Crossing bandwidth, gain_margin, phase_margin;
  std::string error;  ///< why nothing could be estimated ("" when it could)
};

/// d at each of the times t_s (increasing), evaluated as the drive does (T_pos_s: its position-tick period).
std::vector<double> excitation_series(const control::ExciteParams& p, double T_pos_s,
                                      std::span<const double> t_s);

/// Welch cross-spectral estimate of d -> each y (same length as d, sampled at fs_Hz).
struct CrossSpectra {
  std::vector<double> f_Hz, S_dd;
  std::vector<std::vector<std::complex<double>>> S_dy;
  std::vector<std::vector<double>> S_yy;
  std::size_t segments = 0;
};
CrossSpectra welch_cross_spectra(std::span<const double> d, std::span<const std::span<const double>> ys,
                                 double fs_Hz, std::size_t segment, Window w);

/// The loop's response from the input d, i*_qse (r) and the loop's output (i_qse for the current loop,
/// omega for the speed loop), all sampled at fs_Hz; [band_lo, band_hi] the excitation's band.
FreqResponse frequency_response(control::ExciteLoop loop, std::span<const double> d,
                                std::span<const double> r, std::span<const double> out, double fs_Hz,
                                double band_lo_Hz, double band_hi_Hz, const FreqResponseOptions& o);

/// The excitation's band [Hz]: chirp f0..f1, PRBS 0..0.44 / (bit_ticks T_pos).
void excitation_band(const control::ExciteParams& p, double T_pos_s, double& lo_Hz, double& hi_Hz);

/// The one entry point of `smc-sim freqresp` and the workbench's Frequency response dock: a run's
/// samples (times, i*_qse, i_qse, omega) with the excitation `p` that ran at the position-tick period
/// T_pos_s; the samples within the excitation's span and [o.from_s, o.to_s] are analysed.
FreqResponse analyse_loop(control::ExciteLoop loop, std::span<const double> t_s,
                          std::span<const double> i_qse_ref_A, std::span<const double> i_qse_A,
                          std::span<const double> omega_rad_per_s, const control::ExciteParams& p,
                          double T_pos_s, const FreqResponseOptions& o);

/// The same for a run's samples (the simulator's, or a recording read as samples).
FreqResponse analyse_samples(control::ExciteLoop loop, std::span<const Sample> samples,
                             const control::ExciteParams& p, double T_pos_s, const FreqResponseOptions& o);

/// The drive's position-tick period of a scenario [s] (drive.position_divider / drive.f_current_Hz).
double position_period_s(const Scenario& s);

/// "f [Hz],T gain [dB],T phase [deg],L gain [dB],L phase [deg],coherence,coherent" (+ for the speed
/// loop "G gain [dB re rad/s/A],G phase [deg]"), one row per bin; phases wrapped to (-180, 180].
std::string freq_response_csv(const FreqResponse& r);
/// One line: the loop, the data, the coherent points, bandwidth and margins (or "not found").
std::string freq_response_summary(const FreqResponse& r);

/// 20 log10 |z| and the angle in degrees (wrapped to (-180, 180]).
inline double gain_dB(std::complex<double> z) {
  return 20.0 * std::log10(std::abs(z));
}
inline double phase_deg(std::complex<double> z) {
  return std::arg(z) * 57.29577951308232;
}

}  // namespace smc::model
