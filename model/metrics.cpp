#include "model/metrics.h"

#include <cmath>
#include <cstdio>

namespace smc::model {

const MetricField kMetricFields[11] = {
    {"theta_err_max_rad", "rad", &Metrics::theta_err_max_rad, "max |theta_err|"},
    {"theta_err_rms_rad", "rad", &Metrics::theta_err_rms_rad, "RMS theta_err"},
    {"omega_err_max_rad_per_s", "rad/s", &Metrics::omega_err_max_rad_per_s, "max |omega_err|"},
    {"omega_err_rms_rad_per_s", "rad/s", &Metrics::omega_err_rms_rad_per_s, "RMS omega_err"},
    {"i_qse_ref_max_A", "A", &Metrics::i_qse_ref_max_A, "max |i*_qse|"},
    {"s_max_rad_per_s", "rad/s", &Metrics::s_max_rad_per_s, "max |s|"},
    {"time_in_boundary_s", "s", &Metrics::time_in_boundary_s, "time |s| <= phi"},
    {"control_effort_A2s", "A^2 s", &Metrics::control_effort_A2s, "int i*^2 dt"},
    {"chattering_tv_A_per_s", "A/s", &Metrics::chattering_tv_A_per_s, "TV(i*)/s"},
    {"chattering_rms_A", "A", &Metrics::chattering_rms_A, "RMS(i* - mean)"},
    {"current_limited_fraction", "-", &Metrics::current_limited_fraction, "limited fraction"},
};

MetricsSink::MetricsSink(double boundary_rad_per_s, double moving_mean_window_s)
    : boundary_(boundary_rad_per_s), window_s_(moving_mean_window_s) {}

void MetricsSink::add(double t_s, double theta_err_rad, double omega_err_rad_per_s, double i_qse_ref_A,
                      double s_rad_per_s, std::uint32_t flags) {
  if (t_s < 0.0) return;
  const double dt = have_prev_ ? t_s - prev_t_ : 0.0;
  if (!have_prev_) {
    t_first_ = t_s;
  } else if (ring_n_ == 0 && dt > 0) {
    start_ring(dt);
  }
  m_.theta_err_max_rad = std::max(m_.theta_err_max_rad, std::abs(theta_err_rad));
  m_.omega_err_max_rad_per_s = std::max(m_.omega_err_max_rad_per_s, std::abs(omega_err_rad_per_s));
  m_.i_qse_ref_max_A = std::max(m_.i_qse_ref_max_A, std::abs(i_qse_ref_A));
  m_.s_max_rad_per_s = std::max(m_.s_max_rad_per_s, std::abs(s_rad_per_s));
  sum_th2_ += theta_err_rad * theta_err_rad;
  sum_w2_ += omega_err_rad_per_s * omega_err_rad_per_s;
  if (std::abs(s_rad_per_s) <= boundary_) m_.time_in_boundary_s += dt;
  m_.control_effort_A2s += i_qse_ref_A * i_qse_ref_A * dt;
  if (have_prev_) tv_ += std::abs(i_qse_ref_A - prev_i_);
  if (flags & kFlagCurrentLimited) ++limited_;
  // Trailing moving mean over the window; the deviation counts once the window is full.
  if (ring_n_ > 0) {
    ring_sum_ += i_qse_ref_A - ring_[ring_pos_];
    ring_[ring_pos_] = i_qse_ref_A;
    if (++ring_pos_ == ring_.size()) ring_pos_ = 0;  // no integer division per sample
    if (n_ >= ring_n_) {
      const double dev = i_qse_ref_A - ring_sum_ / static_cast<double>(ring_n_);
      sum_dev2_ += dev * dev;
    }
  }
  ++n_;
  prev_t_ = t_s;
  prev_i_ = i_qse_ref_A;
  have_prev_ = true;
}

void MetricsSink::start_ring(double dt) {
  ring_.assign(static_cast<std::size_t>(std::max(1.0, std::round(window_s_ / dt))), 0.0);
  ring_n_ = static_cast<long>(ring_.size());
}

void MetricsSink::finish() {
  if (n_ == 0) return;
  const double n = static_cast<double>(n_);
  m_.samples = n_;
  m_.duration_s = prev_t_ - t_first_;
  m_.theta_err_rms_rad = std::sqrt(sum_th2_ / n);
  m_.omega_err_rms_rad_per_s = std::sqrt(sum_w2_ / n);
  m_.chattering_tv_A_per_s = m_.duration_s > 0 ? tv_ / m_.duration_s : 0.0;
  const long n_dev = n_ - static_cast<long>(ring_.size());
  m_.chattering_rms_A = n_dev > 0 ? std::sqrt(sum_dev2_ / static_cast<double>(n_dev)) : 0.0;
  m_.current_limited_fraction = static_cast<double>(limited_) / n;
}

std::string tracking_verdict(const Metrics& m) {
  char buf[300];
  if (m.current_limited_fraction > 0.2 || m.theta_err_max_rad > 0.5) {
    std::snprintf(
        buf, sizeof buf,
        "tracking lost: max |theta_err| = %.3g rad (the reference was not followed); the current command "
        "was at the current limit for %.0f %% of the run, max |i*_qse| = %.3g A",
        m.theta_err_max_rad, 100.0 * m.current_limited_fraction, m.i_qse_ref_max_A);
    return buf;
  }
  return {};
}

}  // namespace smc::model
