#include "model/spectrum.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

namespace smc::model {
namespace {

constexpr std::size_t kMinSamples = 8;

std::size_t next_pow2(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

// |DTFT| of the windowed, mean-removed trace at f (cycles per sample): the rotation is advanced by
// multiplication and re-seeded exactly every 1024 samples, so rounding does not accumulate.
double dtft_abs(std::span<const double> xw, double f_cycles) {
  std::complex<double> acc{0.0, 0.0};
  const double w = -2.0 * std::numbers::pi * f_cycles;
  const std::complex<double> step = std::polar(1.0, w);
  std::complex<double> rot{1.0, 0.0};
  for (std::size_t n = 0; n < xw.size(); ++n) {
    if ((n & 1023u) == 0) rot = std::polar(1.0, w * static_cast<double>(n));
    acc += xw[n] * rot;
    rot *= step;
  }
  return std::abs(acc);
}

std::vector<double> windowed(std::span<const double> x, const std::vector<double>& w) {
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  std::vector<double> out(x.size());
  for (std::size_t n = 0; n < x.size(); ++n) out[n] = (x[n] - mean) * w[n];
  return out;
}

double sum(const std::vector<double>& v) {
  double s = 0.0;
  for (double a : v) s += a;
  return s;
}

}  // namespace

const char* window_name(Window w) noexcept {
  const char* name = control::name_at(kWindowNameList, static_cast<std::size_t>(w));
  return name ? name : "?";
}

std::optional<Window> parse_window(std::string_view name) noexcept {
  std::size_t i = 0;
  if (!control::find_name(kWindowNameList, name, i)) return std::nullopt;
  return static_cast<Window>(i);
}

std::vector<double> window_coefficients(Window w, std::size_t n) {
  std::vector<double> c(n, 1.0);
  if (n < 2) return c;
  // Periodic (DFT-even) forms: the coherent gain and the main-lobe widths above are exact for them.
  const double d = 2.0 * std::numbers::pi / static_cast<double>(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double x = d * static_cast<double>(k);
    switch (w) {
      case Window::hann:
        c[k] = 0.5 - 0.5 * std::cos(x);
        break;
      case Window::hamming:
        c[k] = 0.54 - 0.46 * std::cos(x);
        break;
      case Window::blackman_harris:
        c[k] = 0.35875 - 0.48829 * std::cos(x) + 0.14128 * std::cos(2 * x) - 0.01168 * std::cos(3 * x);
        break;
      case Window::rectangular:
        break;
    }
  }
  return c;
}

void fft_radix2(std::vector<double>& re, std::vector<double>& im) {
  const std::size_t n = re.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {  // bit reversal
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      std::swap(re[i], re[j]);
      std::swap(im[i], im[j]);
    }
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double a = -2.0 * std::numbers::pi / static_cast<double>(len);
    const std::size_t half = len / 2;
    for (std::size_t k = 0; k < half; ++k) {  // twiddles computed once per stage and k, exactly
      const double wr = std::cos(a * static_cast<double>(k)), wi = std::sin(a * static_cast<double>(k));
      for (std::size_t i = k; i < n; i += len) {
        const std::size_t j = i + half;
        const double tr = re[j] * wr - im[j] * wi, ti = re[j] * wi + im[j] * wr;
        re[j] = re[i] - tr;
        im[j] = im[i] - ti;
        re[i] += tr;
        im[i] += ti;
      }
    }
  }
}

double sample_rate_Hz(std::span<const double> t_s) {
  if (t_s.size() < 2) return 0.0;
  const double span = t_s.back() - t_s.front();
  return span > 0 ? static_cast<double>(t_s.size() - 1) / span : 0.0;
}

Spectrum spectrum(std::span<const double> x, double fs_Hz, Window w) {
  Spectrum s;
  if (x.size() < kMinSamples || !(fs_Hz > 0)) return s;
  const auto win = window_coefficients(w, x.size());
  const double cg = sum(win);
  double sw2 = 0.0;
  for (double c : win) sw2 += c * c;
  const std::size_t nfft = next_pow2(2 * x.size());
  std::vector<double> re(nfft, 0.0), im(nfft, 0.0);
  const auto xw = windowed(x, win);
  std::copy(xw.begin(), xw.end(), re.begin());
  fft_radix2(re, im);
  const std::size_t bins = nfft / 2 + 1;
  s.f_Hz.resize(bins);
  s.amplitude.resize(bins);
  s.psd.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    const double mag2 = re[k] * re[k] + im[k] * im[k];
    const bool edge = k == 0 || k == nfft / 2;  // the image coincides: no doubling
    s.f_Hz[k] = fs_Hz * static_cast<double>(k) / static_cast<double>(nfft);
    s.amplitude[k] = (edge ? 1.0 : 2.0) * std::sqrt(mag2) / cg;
    s.psd[k] = (edge ? 1.0 : 2.0) * mag2 / (fs_Hz * sw2);
  }
  s.fs_Hz = fs_Hz;
  s.resolution_Hz = fs_Hz / static_cast<double>(x.size());
  s.n_samples = x.size();
  s.n_fft = nfft;
  return s;
}

SpectralPeak dominant_peak(std::span<const double> x, const Spectrum& s, Window w, double f_min_Hz) {
  SpectralPeak p;
  if (s.f_Hz.empty() || x.size() != s.n_samples) return p;
  const double floor_Hz =
      std::max(f_min_Hz, kWindowMainLobeBins[static_cast<std::size_t>(w)] * s.resolution_Hz);
  std::size_t best = 0;
  for (std::size_t k = 1; k < s.f_Hz.size(); ++k)
    if (s.f_Hz[k] >= floor_Hz && (best == 0 || s.amplitude[k] > s.amplitude[best])) best = k;
  if (best == 0) return p;
  // The padded bins either side bracket the main lobe's maximum (N_fft >= 2N: the lobe spans >= 4 of
  // them); golden section on |X(f)|, an exact DTFT at each trial.
  const auto win = window_coefficients(w, x.size());
  const auto xw = windowed(x, win);
  const double cg = sum(win);
  const double df = 1.0 / static_cast<double>(s.n_fft);  // cycles per sample
  double lo = std::max(0.0, (static_cast<double>(best) - 1.0) * df);
  double hi = std::min(0.5, (static_cast<double>(best) + 1.0) * df);
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
  double fa = dtft_abs(xw, a), fb = dtft_abs(xw, b);
  for (int it = 0; it < 40 && hi - lo > 1e-6 * df; ++it) {
    if (fa < fb) {
      lo = a;
      a = b;
      fa = fb;
      b = lo + g * (hi - lo);
      fb = dtft_abs(xw, b);
    } else {
      hi = b;
      b = a;
      fb = fa;
      a = hi - g * (hi - lo);
      fa = dtft_abs(xw, a);
    }
  }
  double f = 0.5 * (lo + hi);
  double mag = std::max({dtft_abs(xw, f), fa, fb});
  // Within one data bin of fs/2 a tone and its image are one lobe: read it as the tone at fs/2
  // (amplitude factor 1), e.g. a signum command alternating every sample.
  const bool nyquist = 0.5 - f < 1.0 / static_cast<double>(x.size());
  if (nyquist) {
    f = 0.5;
    mag = dtft_abs(xw, f);
  }
  p.found = true;
  p.f_Hz = f * s.fs_Hz;
  p.amplitude = (nyquist ? 1.0 : 2.0) * mag / cg;
  // The refinement never reads lower than the bin itself (a lobe flattened by a neighbour).
  if (!nyquist) p.amplitude = std::max(p.amplitude, s.amplitude[best]);
  return p;
}

TraceSpectrum analyse_trace(std::span<const double> t_s, std::span<const double> x, double t_lo_s,
                            double t_hi_s, Window w, double f_min_Hz) {
  TraceSpectrum r;
  const std::size_t n = std::min(t_s.size(), x.size());
  const auto first = static_cast<std::size_t>(
      std::lower_bound(t_s.begin(), t_s.begin() + static_cast<std::ptrdiff_t>(n), t_lo_s) - t_s.begin());
  const auto last = static_cast<std::size_t>(
      std::upper_bound(t_s.begin(), t_s.begin() + static_cast<std::ptrdiff_t>(n), t_hi_s) - t_s.begin());
  if (last <= first) return r;
  const auto t = t_s.subspan(first, last - first);
  const auto v = x.subspan(first, last - first);
  r.t_first_s = t.front();
  r.t_last_s = t.back();
  r.spectrum = spectrum(v, sample_rate_Hz(t), w);
  r.peak = dominant_peak(v, r.spectrum, w, f_min_Hz);
  return r;
}

}  // namespace smc::model
