#include "model/freq_response.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/csv.h"

namespace smc::model {
namespace {

constexpr std::size_t kMinSegment = kMinFreqResponseSegment;
constexpr std::size_t kMaxAutoSegment = 16384;

std::size_t floor_pow2(std::size_t n) {
  std::size_t p = 1;
  while (p * 2 <= n) p *= 2;
  return p;
}

// The segment's mean removed and the window applied, transformed: re/im of size n.
void segment_fft(std::span<const double> x, const std::vector<double>& w, std::vector<double>& re,
                 std::vector<double>& im) {
  const std::size_t n = w.size();
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean += x[i];
  mean /= static_cast<double>(n);
  re.assign(n, 0.0);
  im.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) re[i] = (x[i] - mean) * w[i];
  fft_radix2(re, im);
}

// Linear interpolation of y between (x0, y0) and (x1, y1) at the x where `level` is crossed by v.
double at_level(double v0, double v1, double level, double x0, double x1) {
  const double a = v1 == v0 ? 0.0 : (level - v0) / (v1 - v0);
  return x0 + a * (x1 - x0);
}

void read_outs(FreqResponse& r) {
  const double level_dB = 20.0 * std::log10(1.0 / std::sqrt(2.0));
  // Unwrapped phase of L along the coherent points (each step taken as the smallest turn).
  std::vector<double> phase(r.f_Hz.size(), 0.0);
  bool have = false, gain_done = false, phase_done = false, bw_done = false;
  std::size_t prev = 0;
  for (std::size_t k = 0; k < r.f_Hz.size(); ++k) {
    if (!r.coherent[k]) continue;
    phase[k] = phase_deg(r.L[k]);
    if (!have) {
      have = true;
      prev = k;
      continue;
    }
    while (phase[k] - phase[prev] > 180.0) phase[k] -= 360.0;
    while (phase[k] - phase[prev] <= -180.0) phase[k] += 360.0;
    const double f0 = r.f_Hz[prev], f1 = r.f_Hz[k];
    const double tb0 = gain_dB(r.T[prev]), tb1 = gain_dB(r.T[k]);
    if (!bw_done && tb0 >= level_dB && tb1 < level_dB) {
      bw_done = true;
      r.bandwidth = {true, at_level(tb0, tb1, level_dB, f0, f1), level_dB};
    }
    const double lg0 = gain_dB(r.L[prev]), lg1 = gain_dB(r.L[k]);
    if (!gain_done && lg0 >= 0.0 && lg1 < 0.0) {
      gain_done = true;
      const double f = at_level(lg0, lg1, 0.0, f0, f1);
      const double p = at_level(f0, f1, f, phase[prev], phase[k]);
      r.phase_margin = {true, f, 180.0 + p};
    }
    if (!phase_done && phase[prev] > -180.0 && phase[k] <= -180.0) {
      phase_done = true;
      const double f = at_level(phase[prev], phase[k], -180.0, f0, f1);
      const double g = at_level(f0, f1, f, lg0, lg1);
      r.gain_margin = {true, f, -g};
    }
    prev = k;
  }
}

}  // namespace

std::vector<double> excitation_series(const control::ExciteParams& p, double T_pos_s,
                                      std::span<const double> t_s) {
  std::vector<double> d(t_s.size());
  control::ExciteState state{};
  for (std::size_t i = 0; i < t_s.size(); ++i)
    d[i] = static_cast<double>(control::excitation_at(p, state, static_cast<control::real_t>(t_s[i]),
                                                      static_cast<control::real_t>(T_pos_s)));
  return d;
}

void excitation_band(const control::ExciteParams& p, double T_pos_s, double& lo_Hz, double& hi_Hz) {
  if (control::excite_signal(p) == control::ExciteSignal::chirp) {
    lo_Hz = static_cast<double>(p.f0_Hz);
    hi_Hz = static_cast<double>(p.f1_Hz);
    return;
  }
  lo_Hz = 0.0;
  hi_Hz = 0.44 / (std::max(1.0, std::round(static_cast<double>(p.prbs_bit_ticks))) * T_pos_s);
  hi_Hz = std::min(hi_Hz, 0.5 / T_pos_s);
}

CrossSpectra welch_cross_spectra(std::span<const double> d, std::span<const std::span<const double>> ys,
                                 double fs_Hz, std::size_t segment, Window w) {
  CrossSpectra c;
  const std::size_t n = floor_pow2(segment);
  if (n < kMinSegment || d.size() < n || !(fs_Hz > 0)) return c;
  for (const auto& y : ys)
    if (y.size() != d.size()) return c;
  const auto win = window_coefficients(w, n);
  const std::size_t bins = n / 2;
  c.f_Hz.resize(bins);
  for (std::size_t k = 0; k < bins; ++k)
    c.f_Hz[k] = fs_Hz * static_cast<double>(k + 1) / static_cast<double>(n);
  c.S_dd.assign(bins, 0.0);
  c.S_dy.assign(ys.size(), std::vector<std::complex<double>>(bins));
  c.S_yy.assign(ys.size(), std::vector<double>(bins, 0.0));
  std::vector<double> dre, dim, yre, yim;
  const std::size_t hop = n / 2;
  for (std::size_t at = 0; at + n <= d.size(); at += hop) {
    segment_fft(d.subspan(at, n), win, dre, dim);
    for (std::size_t k = 0; k < bins; ++k) c.S_dd[k] += dre[k + 1] * dre[k + 1] + dim[k + 1] * dim[k + 1];
    for (std::size_t j = 0; j < ys.size(); ++j) {
      segment_fft(ys[j].subspan(at, n), win, yre, yim);
      for (std::size_t k = 0; k < bins; ++k) {
        const std::complex<double> D{dre[k + 1], dim[k + 1]}, Y{yre[k + 1], yim[k + 1]};
        c.S_dy[j][k] += std::conj(D) * Y;
        c.S_yy[j][k] += std::norm(Y);
      }
    }
    ++c.segments;
  }
  return c;
}

FreqResponse frequency_response(control::ExciteLoop loop, std::span<const double> d,
                                std::span<const double> r, std::span<const double> out, double fs_Hz,
                                double band_lo_Hz, double band_hi_Hz, const FreqResponseOptions& o) {
  FreqResponse fr;
  fr.loop = loop;
  fr.n_samples = d.size();
  fr.band_lo_Hz = band_lo_Hz;
  fr.band_hi_Hz = band_hi_Hz;
  const std::size_t segment = o.segment != 0
                                  ? floor_pow2(o.segment)
                                  : std::clamp(floor_pow2(d.size() / 4), kMinSegment, kMaxAutoSegment);
  if (d.size() < segment || segment < kMinSegment) {
    fr.error = "too few samples: " + std::to_string(d.size()) + " in the analysed range, a segment needs " +
               std::to_string(std::max(segment, kMinSegment));
    return fr;
  }
  const std::span<const double> ys[] = {r, out};
  const CrossSpectra c = welch_cross_spectra(d, ys, fs_Hz, segment, o.window);
  if (c.f_Hz.empty()) {
    fr.error = "the signals are not of one length, or the sample rate is not positive";
    return fr;
  }
  fr.segment = segment;
  fr.segments = c.segments;
  fr.fs_Hz = fs_Hz;
  fr.resolution_Hz = fs_Hz / static_cast<double>(segment);
  fr.f_Hz = c.f_Hz;
  const std::size_t bins = c.f_Hz.size();
  fr.T.resize(bins);
  fr.L.resize(bins);
  fr.G.resize(bins);
  fr.coherence.resize(bins);
  fr.coherent.resize(bins);
  for (std::size_t k = 0; k < bins; ++k) {
    const auto coh = [&](std::size_t j) {
      const double den = c.S_dd[k] * c.S_yy[j][k];
      return den > 0 ? std::norm(c.S_dy[j][k]) / den : 0.0;
    };
    const std::complex<double> s_dr = c.S_dy[0][k], s_do = c.S_dy[1][k];
    const bool usable = c.S_dd[k] > 0 && std::abs(s_dr) > 0;
    if (loop == control::ExciteLoop::current) {
      fr.T[k] = usable ? s_do / s_dr : 0.0;
      fr.L[k] = fr.T[k] / (1.0 - fr.T[k]);
      fr.G[k] = fr.T[k];
    } else {
      const std::complex<double> S = usable ? s_dr / c.S_dd[k] : 1.0;
      fr.L[k] = 1.0 / S - 1.0;
      fr.T[k] = 1.0 - S;
      fr.G[k] = usable ? s_do / s_dr : 0.0;
    }
    fr.coherence[k] = std::min(coh(0), coh(1));
    const double f = c.f_Hz[k];
    fr.coherent[k] = usable && fr.coherence[k] >= o.min_coherence && f >= band_lo_Hz && f <= band_hi_Hz &&
                     std::isfinite(std::abs(fr.L[k]));
  }
  read_outs(fr);
  return fr;
}

FreqResponse analyse_loop(control::ExciteLoop loop, std::span<const double> t_s,
                          std::span<const double> i_qse_ref_A, std::span<const double> i_qse_A,
                          std::span<const double> omega_rad_per_s, const control::ExciteParams& p,
                          double T_pos_s, const FreqResponseOptions& o) {
  FreqResponse fr;
  fr.loop = loop;
  if (control::excite_signal(p) == control::ExciteSignal::off) {
    fr.error = "the run has no excitation (excite.signal = off)";
    return fr;
  }
  const std::size_t n = std::min({t_s.size(), i_qse_ref_A.size(), i_qse_A.size(), omega_rad_per_s.size()});
  const double lo = std::max(o.from_s, static_cast<double>(p.start_s));
  // With a tail after the excitation's end: the loop's response to its last samples (a tenth of the
  // excitation's length, d = 0 there), which a window ending with d would cut off.
  const double hi = std::min(o.to_s, static_cast<double>(p.start_s + p.sweep_s * control::real_t(1.1)));
  const auto t = t_s.first(n);
  const auto first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), lo) - t.begin());
  const auto last = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), hi) - t.begin());
  if (last <= first + 1) {
    fr.error = "no samples in the excitation's time range";
    return fr;
  }
  const std::size_t m = last - first;
  const auto ts = t.subspan(first, m);
  const std::vector<double> d = excitation_series(p, T_pos_s, ts);
  const auto out = loop == control::ExciteLoop::current ? i_qse_A : omega_rad_per_s;
  double band_lo = 0, band_hi = 0;
  excitation_band(p, T_pos_s, band_lo, band_hi);
  fr = frequency_response(loop, d, i_qse_ref_A.subspan(first, m), out.subspan(first, m), sample_rate_Hz(ts),
                          band_lo, band_hi, o);
  fr.t_first_s = ts.front();
  fr.t_last_s = ts.back();
  return fr;
}

FreqResponse analyse_samples(control::ExciteLoop loop, std::span<const Sample> samples,
                             const control::ExciteParams& p, double T_pos_s, const FreqResponseOptions& o) {
  std::vector<double> t(samples.size()), r(samples.size()), i(samples.size()), w(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    t[k] = samples[k].t_s;
    r[k] = samples[k].i_qse_ref_A;
    i[k] = samples[k].i_qse_A;
    w[k] = samples[k].omega_rad_per_s;
  }
  return analyse_loop(loop, t, r, i, w, p, T_pos_s, o);
}

double position_period_s(const Scenario& s) {
  return static_cast<double>(s.drive.position_divider) / static_cast<double>(s.drive.f_current_Hz);
}

std::string freq_response_csv(const FreqResponse& r) {
  const bool speed = r.loop == control::ExciteLoop::speed;
  std::string csv;
  io::CsvWriter head(csv);
  head.field("f [Hz]")
      .field("T gain [dB]")
      .field("T phase [deg]")
      .field("L gain [dB]")
      .field("L phase [deg]");
  head.field("coherence").field("coherent");
  if (speed) head.field("G gain [dB re rad/s/A]").field("G phase [deg]");
  head.end_row();
  for (std::size_t k = 0; k < r.f_Hz.size(); ++k) {
    io::CsvWriter row(csv);
    row.number(r.f_Hz[k]).number(gain_dB(r.T[k]), 7).number(phase_deg(r.T[k]), 7);
    row.number(gain_dB(r.L[k]), 7).number(phase_deg(r.L[k]), 7).number(r.coherence[k], 6);
    row.number(r.coherent[k] ? 1.0 : 0.0);
    if (speed) row.number(gain_dB(r.G[k]), 7).number(phase_deg(r.G[k]), 7);
    row.end_row();
  }
  return csv;
}

std::string freq_response_summary(const FreqResponse& r) {
  char buf[600];
  const std::size_t used = static_cast<std::size_t>(std::count(r.coherent.begin(), r.coherent.end(), 1));
  std::snprintf(buf, sizeof buf,
                "%s loop, %.6g .. %.6g s (%zu samples at %.6g Hz; segment %zu, %zu averages, resolution %.4g "
                "Hz): %zu of %zu points coherent in %.4g .. %.4g Hz",
                r.loop == control::ExciteLoop::speed ? "speed" : "current", r.t_first_s, r.t_last_s,
                r.n_samples, r.fs_Hz, r.segment, r.segments, r.resolution_Hz, used, r.f_Hz.size(),
                r.band_lo_Hz, r.band_hi_Hz);
  std::string s = buf;
  const auto put = [&](const char* what, const Crossing& c, const char* fmt) {
    if (!c.found) {
      s += std::string("; ") + what + " not found";
      return;
    }
    std::snprintf(buf, sizeof buf, fmt, c.value, c.f_Hz);
    s += std::string("; ") + what + " " + buf;
  };
  if (r.bandwidth.found) {
    std::snprintf(buf, sizeof buf, "; bandwidth (-3 dB) %.4g Hz", r.bandwidth.f_Hz);
    s += buf;
  } else {
    s += "; bandwidth (-3 dB) not found";
  }
  put("gain margin", r.gain_margin, "%.3g dB at %.4g Hz");
  put("phase margin", r.phase_margin, "%.3g deg at %.4g Hz");
  return s;
}

}  // namespace smc::model
