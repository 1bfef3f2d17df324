#include "model/metrics.h"

#include <cmath>
#include <cstdio>

namespace smc::model {

const MetricField kMetricFields[15] = {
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
    {"step_rise_time_s", "s", &Metrics::step_rise_time_s, "rise 10-90 %"},
    {"step_overshoot_pct", "%", &Metrics::step_overshoot_pct, "overshoot"},
    {"step_settling_time_s", "s", &Metrics::step_settling_time_s, "settling (2 %)"},
    {"step_steady_error_rad", "rad", &Metrics::step_steady_error_rad, "steady-state error"},
};

std::optional<StepMove> step_move(const control::ReferenceParams& p) {
  StepMove m;
  m.reference = p;
  switch (control::reference_kind(p)) {
    case control::ReferenceKind::step:
      m.distance_rad = p.step_rad;
      m.t_start_s = p.step_t0_s;
      break;
    case control::ReferenceKind::trapezoid:
      m.distance_rad = p.trap_distance_rad;
      m.t_start_s = p.trap_t0_s;
      break;
    default:
      return std::nullopt;
  }
  if (m.distance_rad == 0.0) return std::nullopt;
  m.t_end_s = control::reference_motion_end_s(p, nullptr);
  return m;
}

MetricsSink::MetricsSink(double boundary_rad_per_s, double moving_mean_window_s, std::optional<StepMove> step)
    : boundary_(boundary_rad_per_s), window_s_(moving_mean_window_s), step_(step) {}

void MetricsSink::start_ring(double dt) {
  ring_.assign(static_cast<std::size_t>(std::max(1.0, std::round(window_s_ / dt))), 0.0);
  ring_n_ = static_cast<long>(ring_.size());
  if (step_) steady_.assign(static_cast<std::size_t>(std::max(1.0, std::round(kSteadyWindow_s / dt))), 0.0);
}

void MetricsSink::add_step(double t_s, double theta_err_rad) {
  const StepMove& m = *step_;
  if (t_s < m.t_start_s) return;
  const double theta_ref = static_cast<double>(control::reference_at(m.reference, nullptr, t_s).theta_rad);
  const double theta = theta_ref + theta_err_rad;
  const double y = theta / m.distance_rad;
  // First crossings of 10 % and 90 %, interpolated between this sample and the previous one.
  const auto crossing = [&](double level) {
    if (!step_have_prev_ || y == step_prev_y_) return t_s;
    return step_prev_t_ + (level - step_prev_y_) / (y - step_prev_y_) * (t_s - step_prev_t_);
  };
  if (std::isnan(t10_) && y >= 0.1) t10_ = crossing(0.1);
  if (std::isnan(t90_) && y >= 0.9) t90_ = crossing(0.9);
  y_max_ = std::max(y_max_, y);
  if (t_s >= m.t_end_s) {
    any_after_end_ = true;
    const bool outside = std::abs(theta - m.distance_rad) > kSettlingBand * std::abs(m.distance_rad);
    if (outside) {
      last_outside_t_ = t_s;
      after_outside_ = true;
    } else if (after_outside_) {
      first_inside_after_ = t_s;
      after_outside_ = false;
    }
    if (!steady_.empty()) {
      steady_[steady_pos_] = theta_err_rad;
      if (++steady_pos_ == steady_.size()) steady_pos_ = 0;
      steady_n_ = std::min(steady_n_ + 1, steady_.size());
    }
  }
  step_prev_t_ = t_s;
  step_prev_y_ = y;
  step_have_prev_ = true;
}

void MetricsSink::finish_step() {
  if (!step_ || !step_have_prev_) return;
  const StepMove& m = *step_;
  m_.step_rise_time_s = std::isnan(t90_) ? kNaN : t90_ - t10_;
  m_.step_overshoot_pct = 100.0 * std::max(0.0, y_max_ - 1.0);
  if (!any_after_end_ || after_outside_)
    m_.step_settling_time_s = kNaN;
  else if (std::isnan(last_outside_t_))
    m_.step_settling_time_s = 0.0;
  else
    m_.step_settling_time_s = first_inside_after_ - m.t_end_s;
  if (steady_n_ > 0) {
    double sum = 0.0;
    for (std::size_t k = 0; k < steady_n_; ++k) sum += steady_[k];
    m_.step_steady_error_rad = sum / static_cast<double>(steady_n_);
  }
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
  finish_step();
}

std::string tracking_verdict(const Metrics& m) {
  char buf[300];
  // A step starts with |theta_err| = the step: judge a step or trapezoid move by whether it settled.
  const bool step = !std::isnan(m.step_overshoot_pct);
  if (step && m.current_limited_fraction <= 0.2 && std::isnan(m.step_settling_time_s)) {
    std::snprintf(buf, sizeof buf,
                  "tracking lost: the step response did not settle within %g %% of the move by the end of "
                  "the run (steady-state error %.3g rad)",
                  100 * kSettlingBand, m.step_steady_error_rad);
    return buf;
  }
  if (m.current_limited_fraction > 0.2 || (!step && m.theta_err_max_rad > 0.5)) {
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
