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
// Step response, for a step or trapezoid reference moving theta from 0 to D (step_rad, trap_distance_rad)
// from t_start (step_t0_s, trap_t0_s); the reference's motion ends at t_end (step: t_start, trapezoid:
// the end of the move, control::reference_motion_end_s). theta = theta_ref(t) + theta_err (measured);
// y = theta / D, the normalised response. NaN when not applicable (another reference kind, D = 0) or not
// reached (below):
//   step_rise_time       t(y >= 0.9) - t(y >= 0.1), first crossings after t_start, linearly
//                        interpolated between samples; NaN if y never reaches 0.9             [s]
//   step_overshoot       100 max(0, max y - 1) over t >= t_start                              [%]
//   step_settling_time   from t_end until |theta - D| <= kSettlingBand |D| for good (the first sample
//                        after the last one outside the band); 0 if never outside after t_end; NaN
//                        if the run ends outside it or before t_end                            [s]
//   step_steady_error    mean theta_err over the last kSteadyWindow_s of the run (the samples at or
//                        after t_end in it; NaN if none)                                       [rad]
// Integrals use the sample interval; the figures therefore depend on the output rate (5 kHz default).
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "control/reference.h"
#include "model/sample.h"

namespace smc::model {

inline constexpr double kNaN = __builtin_nan("");
inline constexpr double kSettlingBand = 0.02;   ///< the settling band, a fraction of |D|
inline constexpr double kSteadyWindow_s = 0.1;  ///< the steady-state error's averaging window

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
  double step_rise_time_s = kNaN, step_overshoot_pct = kNaN, step_settling_time_s = kNaN;
  double step_steady_error_rad = kNaN;
  double duration_s = 0;
  long samples = 0;
};

struct MetricField {
  const char* key;  ///< with the unit, as in files: "theta_err_max_rad"
  const char* unit;
  double Metrics::*field;
  const char* label;
};
extern const MetricField kMetricFields[15];

/// The move a step-response metric is measured on: from the reference (kinds step and trapezoid).
struct StepMove {
  control::ReferenceParams reference;
  double t_start_s = 0, t_end_s = 0;
  double distance_rad = 0;  ///< D
};
/// The reference's move, or nullopt for the other kinds and D = 0.
std::optional<StepMove> step_move(const control::ReferenceParams& p);

class MetricsSink final : public SampleSink {
 public:
  /// step: the step-response metrics' move (step_move()); without one they stay NaN.
  explicit MetricsSink(double boundary_rad_per_s = 0.8, double moving_mean_window_s = 2e-3,
                       std::optional<StepMove> step = std::nullopt);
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
  [[gnu::noinline]] void start_ring(double dt);                       // once per run: off the per-sample path
  [[gnu::noinline]] void add_step(double t_s, double theta_err_rad);  // only with a step move
  void finish_step();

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
  // Step response.
  std::optional<StepMove> step_;
  double step_prev_t_ = 0, step_prev_y_ = 0, t10_ = kNaN, t90_ = kNaN, y_max_ = -1e300;
  bool step_have_prev_ = false;
  double last_outside_t_ = kNaN;      // the last sample at or after t_end outside the band
  bool after_outside_ = false;        // that sample is the latest one (the run ends outside)
  double first_inside_after_ = kNaN;  // the first sample after the last one outside
  bool any_after_end_ = false;
  std::vector<double> steady_;  // ring of the last kSteadyWindow_s of theta_err at or after t_end
  std::size_t steady_pos_ = 0, steady_n_ = 0;
};

// Inline: ClosedLoop::run(MetricsSink&) inlines it into its tick (5000 samples per simulated second).
inline void MetricsSink::add(double t_s, double theta_err_rad, double omega_err_rad_per_s, double i_qse_ref_A,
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
  if (step_) add_step(t_s, theta_err_rad);
  ++n_;
  prev_t_ = t_s;
  prev_i_ = i_qse_ref_A;
  have_prev_ = true;
}

/// A plain-language verdict when the controller did not hold the reference (e.g. the full DC load
/// is beyond the 9 A switching gains), or an empty string: max |theta_err| > 0.5 rad, or for a step
/// or trapezoid move (step metrics present) a response that did not settle; or the command at the
/// current limit for more than 20 % of the run.
std::string tracking_verdict(const Metrics& m);

}  // namespace smc::model
