#pragma once
// Spectrum of one uniformly sampled trace (the chattering of i*_qse, or any other sample column).
//
// Input: the values x_0 .. x_{N-1} [unit] at the sample rate fs [Hz], a window w_n and a peak-search
// floor f_min [Hz]. The mean is removed first (a DC offset would leak into the low bins).
// Output (spectrum()): the one-sided spectrum of the windowed trace zero-padded to the next power of two
// of at least 2N (radix-2 FFT), bins f_k = k fs / N_fft, k = 0 .. N_fft/2:
//   amplitude_k = 2 |X_k| / sum(w)            [unit]      amplitude-corrected: a sinusoid of amplitude a
//                                                         at a bin's frequency reads a there (factor 1, not
//                                                         2, at 0 and fs/2, where the image coincides)
//   psd_k       = 2 |X_k|^2 / (fs sum(w^2))  [unit^2/Hz] power-corrected (one-sided density; its sum
//                                                         times fs/N_fft is the variance)
// The resolution of the data is fs/N (one "bin" below); zero padding only interpolates between them.
// dominant_peak(): the largest amplitude bin at f >= max(f_min, the window's main-lobe half width),
// refined by maximising |X(f)| of the windowed trace's DTFT over the padded bins either side (golden
// section, an exact DTFT at each trial frequency): a sinusoid reads its frequency to a small fraction
// of a bin and its amplitude without the window's scalloping loss (Hann: up to -1.42 dB at half a bin).
// Within one bin of fs/2 a tone and its mirror image are one lobe: the peak is read as a tone at fs/2.
// Windows: Hann, Hamming, Blackman-Harris (4 terms, -92 dB side lobes), rectangular (kWindowNames).
#include <cstddef>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "control/param_spec.h"

namespace smc::model {

enum class Window : unsigned char { hann, hamming, blackman_harris, rectangular };
inline constexpr std::size_t kWindowCount = 4;
/// The windows' names, indexed by the enum: the CLI's --window and the workbench's list.
inline constexpr const char* kWindowNames[kWindowCount] = {"hann", "hamming", "blackman-harris",
                                                           "rectangular"};
inline constexpr control::ParamNames kWindowNameList{kWindowNames, kWindowCount};
/// Half width of each window's main lobe in bins of the data (fs/N): a peak is searched beyond it.
inline constexpr double kWindowMainLobeBins[kWindowCount] = {2.0, 2.0, 4.0, 1.0};

const char* window_name(Window w) noexcept;
std::optional<Window> parse_window(std::string_view name) noexcept;  ///< exact name; nullopt if none

/// The default floor of the peak search [Hz]: above the paper references' motion (cos1 with T = 1.3 s
/// has its energy below ~10 Hz), so the peak of i*_qse is its chattering, not the move.
inline constexpr double kDefaultPeakMinHz = 20.0;

struct Spectrum {
  std::vector<double> f_Hz;       ///< bin frequencies, 0 .. fs/2
  std::vector<double> amplitude;  ///< [unit]
  std::vector<double> psd;        ///< [unit^2/Hz]
  double fs_Hz = 0;
  double resolution_Hz = 0;  ///< fs / N (the data's bin)
  std::size_t n_samples = 0, n_fft = 0;
};

struct SpectralPeak {
  bool found = false;  ///< false: fewer than 8 samples, or no bin at or above the floor
  double f_Hz = 0;
  double amplitude = 0;  ///< [unit]
};

/// The window's N coefficients.
std::vector<double> window_coefficients(Window w, std::size_t n);
/// The spectrum of x (see above). Empty (no bins) for fewer than 8 samples or fs <= 0.
Spectrum spectrum(std::span<const double> x, double fs_Hz, Window w);
/// The dominant peak of x at or above f_min_Hz; `s` must be spectrum(x, fs_Hz, w).
SpectralPeak dominant_peak(std::span<const double> x, const Spectrum& s, Window w, double f_min_Hz);

/// In-place radix-2 FFT of re/im (size a power of two), X_k = sum x_n e^{-j 2 pi k n / N}.
void fft_radix2(std::vector<double>& re, std::vector<double>& im);

/// The sample rate of sample times t (uniform spacing assumed): (N - 1) / (t_last - t_first); 0 if
/// fewer than two or not increasing.
double sample_rate_Hz(std::span<const double> t_s);

/// The one entry point of the workbench's Spectrum dock and `smc-sim spectrum`: the samples of a trace
/// (times t_s, values x, the same length, times increasing) with t_lo <= t <= t_hi, their spectrum and
/// its dominant peak at or above f_min_Hz.
struct TraceSpectrum {
  Spectrum spectrum;
  SpectralPeak peak;
  double t_first_s = 0, t_last_s = 0;  ///< of the samples used
};
TraceSpectrum analyse_trace(std::span<const double> t_s, std::span<const double> x, double t_lo_s,
                            double t_hi_s, Window w, double f_min_Hz = kDefaultPeakMinHz);

}  // namespace smc::model
