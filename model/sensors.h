#pragma once
// Measurement models (spec section 6: ideal by default, judgement 13; resolution and filtering are
// options).
//
// Encoder. Input: true mechanical angle theta [rad] and speed omega [rad/s] at each sample, and the
//   sample period T_s [s]. Output: measured angle and speed estimate.
//   Quadrature, 4*lines counts per revolution, q = 2 pi / (4 lines):  theta_m = floor(theta/q) q;
//   omega_raw = (theta_m[k] - theta_m[k-1]) / T_s  (encoder_lines = 0: theta_m = theta, omega_raw = omega);
//   optional first-order low pass  y += a (omega_raw - y),  a = 1 - exp(-2 pi f_c T_s)  (f_c = 0: none).
//   The encoder counts with encoder_direction (+1 with the shaft, -1 reversed).
// Current sensor. Input: true phase current i [A]. Output: i + offset (+ the phase's own offset on
//   phases a and b) + white Gaussian noise of SD current_noise_A (CurrentNoise: independent per phase
//   and sample, a fixed generator seeded by noise_seed, so a run is repeatable), rounded to the ADC
//   step 2 I_fs / 2^bits and clamped to +-I_fs (adc_bits = 0: offset and noise only, no quantisation
//   or clamp). A common offset on all three phases is invisible to the
//   drive (the Clarke transform removes it); the per-phase ones are what commissioning measures.
#include <span>
#include <string>
#include <vector>

#include "model/param_table.h"
#include "model/plant_params.h"  // SMC_DECLARE_FIELD, shared by every parameter table

namespace smc::model {

// X(field, symbol, unit, default, min, max, min_inclusive, max_inclusive, integer, help)
#define SMC_SENSOR_PARAMS(X)                                                                         \
  X(encoder_lines, "lines", "-", 0.0, 0.0, 1e6, true, true, true,                                    \
    "Encoder lines per revolution (4 counts each, quadrature); 0: ideal position and speed")         \
  X(speed_filter_Hz, "f_speed", "Hz", 0.0, 0.0, 1e5, true, true, false,                              \
    "First-order low-pass cut-off on the speed estimate (the true speed when lines = 0); 0: none")   \
  X(current_offset_A, "i_offset", "A", 0.0, -10.0, 10.0, true, true, false,                          \
    "Offset added to every measured phase current (also with an ideal ADC)")                         \
  X(current_offset_a_A, "i_offset,a", "A", 0.0, -10.0, 10.0, true, true, false,                      \
    "Offset of phase a's current sensor, on top of i_offset")                                        \
  X(current_offset_b_A, "i_offset,b", "A", 0.0, -10.0, 10.0, true, true, false,                      \
    "Offset of phase b's current sensor, on top of i_offset")                                        \
  X(encoder_direction, "enc dir", "-", 1.0, -1.0, 1.0, true, true, true,                             \
    "+1: the encoder counts with the shaft's positive direction; -1: mounted reversed (0 as +1)")    \
  X(adc_bits, "adc bits", "-", 0.0, 0.0, 24.0, true, true, true,                                     \
    "Current ADC resolution over +-I_fs, rounded to the nearest step; 0: ideal (no step, no clamp)") \
  X(current_full_scale_A, "I_fs", "A", 50.0, 0.0, 1e4, false, true, false,                           \
    "Current sensor full scale; readings clamp to +-I_fs when adc_bits > 0")                         \
  X(current_noise_A, "sigma_i", "A", 0.0, 0.0, 100.0, true, true, false,                             \
    "Standard deviation of white Gaussian noise on each measured phase current, before the ADC's "   \
    "rounding; 0: none")                                                                             \
  X(noise_seed, "seed", "-", 1.0, 0.0, 4294967295.0, true, true, true,                               \
    "Seed of the current sensors' noise: the same seed gives the same noise, so runs are repeatable")

struct SensorParams {
  SMC_SENSOR_PARAMS(SMC_DECLARE_FIELD)
};

/// The sensor table, in declaration order.
std::span<const FieldSpec<SensorParams>> sensor_param_table();

/// Range checks of every field (there are no cross-field rules yet).
std::vector<std::string> validate_sensors(const SensorParams& p);

/// One encoder count [rad]; 0 for the ideal encoder.
double encoder_count_rad(double encoder_lines);

struct EncoderSample {
  double theta_meas_rad;
  double omega_meas_rad_per_s;
};

/// Encoder with speed estimation. Holds only the previous count and the filter state (no heap).
class Encoder {
 public:
  explicit Encoder(const SensorParams& p) noexcept;

  /// Samples the shaft dt_s after the previous sample. The first sample after construction or
  /// reset() has no history, so its differenced speed is 0; dt_s <= 0 keeps the last speed.
  EncoderSample sample(double theta_rad, double omega_rad_per_s, double dt_s) noexcept;
  void reset() noexcept;

  double count_rad() const { return q_rad_; }

 private:
  double q_rad_;
  double f_c_Hz_;
  bool has_prev_ = false;
  double prev_theta_meas_rad_ = 0.0;
  double omega_filt_rad_per_s_ = 0.0;
};

/// One ADC step [A]; 0 for the ideal sensor.
double current_step_A(const SensorParams& p) noexcept;

/// Measured phase current [A] (offset plus the phase's own `phase_offset_A`, quantisation to the
/// nearest step, clamp).
double measure_current_A(const SensorParams& p, double i_A, double phase_offset_A = 0.0) noexcept;

/// The current sensors' white noise: sd * N(0, 1) per call, from splitmix64 (seeded by noise_seed)
/// through Box-Muller; the same seed gives the same sequence (repeatable runs). No heap.
class CurrentNoise {
 public:
  explicit CurrentNoise(const SensorParams& p) noexcept;
  bool active() const { return sd_A_ > 0.0; }
  double next_A() noexcept;

 private:
  double uniform() noexcept;  ///< in (0, 1)
  double sd_A_;
  unsigned long long state_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

/// The angle and speed the drive reads for the encoder's: its counts converted with the drive's
/// belief (encoder_lines, 0: the encoder's own) and the encoder's direction; 1 for a matched encoder.
double encoder_reading_scale(const SensorParams& p, double drive_encoder_lines) noexcept;

}  // namespace smc::model
