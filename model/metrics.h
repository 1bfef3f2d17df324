#pragma once
// Run metrics, accumulated sample by sample (a SampleSink), over the samples with t >= 0:
//
//   theta_err_max, theta_err_rms     max |theta_err|, sqrt(mean theta_err^2)              [rad]
//   omega_err_max, omega_err_rms     the same for omega_err                               [rad/s]
//   i_qse_ref_max                    max |i*_qse|                                          [A]
//   s_max                            max |s|                                               [rad/s]
//   time_in_boundary                 time with |s| <= boundary (default phi = 0.8 rad/s)   [s]
//   control_effort                   integral of i*_qse^2 dt                               [A^2 s]
//   chattering_tv                    total variation sum |i*_k - i*_k-1| per second       [A/s]
//   chattering_rms                   RMS of i*_qse minus its trailing moving mean (window) [A]
//   current_limited_fraction         fraction of samples with the current command limited  [-]
// Integrals use the sample interval; the figures therefore depend on the output rate (5 kHz default).
#include <string>
#include <vector>

#include "model/sample.h"

namespace smc::model {

struct Metrics {
  double theta_err_max_rad = 0, theta_err_rms_rad = 0;
  double omega_err_max_rad_per_s = 0, omega_err_rms_rad_per_s = 0;
  double i_qse_ref_max_A = 0;
  double s_max_rad_per_s = 0;
  double time_in_boundary_s = 0;
  double control_effort_A2s = 0;
  double chattering_tv_A_per_s = 0;
  double chattering_rms_A = 0;
  double current_limited_fraction = 0;
  double duration_s = 0;
  long samples = 0;
};

struct MetricField {
  const char* key;  ///< with the unit, as in files: "theta_err_max_rad"
  const char* unit;
  double Metrics::*field;
  const char* label;
};
extern const MetricField kMetricFields[11];

class MetricsSink final : public SampleSink {
 public:
  explicit MetricsSink(double boundary_rad_per_s = 0.8, double moving_mean_window_s = 2e-3);
  void on_sample(const Sample& s) override {
    add(s.t_s, s.theta_err_rad, s.omega_err_rad_per_s, s.i_qse_ref_A, s.s_rad_per_s, s.flags);
  }
  /// on_sample() given only the fields the metrics read: a source that knows its sink is a plain
  /// MetricsSink (nothing else receives the samples: ClosedLoop::run(MetricsSink&)) need not build
  /// the rest of each sample.
  void add(double t_s, double theta_err_rad, double omega_err_rad_per_s, double i_qse_ref_A,
           double s_rad_per_s, std::uint32_t flags);
  void finish() override;
  const Metrics& metrics() const { return m_; }

 private:
  [[gnu::noinline]] void start_ring(double dt);  // once per run: off the per-sample path

  double boundary_;
  double window_s_;
  Metrics m_;
  double sum_th2_ = 0, sum_w2_ = 0, sum_dev2_ = 0, tv_ = 0;
  long limited_ = 0, n_ = 0;
  double prev_t_ = 0, prev_i_ = 0, t_first_ = 0;
  bool have_prev_ = false;
  std::vector<double> ring_;  // recent i*_qse for the moving mean
  std::size_t ring_pos_ = 0;
  long ring_n_ = 0;  // ring_.size(), 0 until the sample interval is known
  double ring_sum_ = 0;
};

/// A plain-language verdict when the controller did not hold the reference (e.g. the full DC load
/// is beyond the 9 A switching gains), or an empty string.
std::string tracking_verdict(const Metrics& m);

}  // namespace smc::model
