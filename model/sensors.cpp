#include "model/sensors.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace smc::model {

#define SMC_SENSOR_ROW(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) \
  {SMC_PARAM_SPEC(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help), &SensorParams::name},

namespace {
const FieldSpec<SensorParams> kSensorTable[] = {SMC_SENSOR_PARAMS(SMC_SENSOR_ROW)};
}

std::span<const FieldSpec<SensorParams>> sensor_param_table() {
  return kSensorTable;
}

std::vector<std::string> validate_sensors(const SensorParams& p) {
  return validate_params(sensor_param_table(), p);
}

double encoder_count_rad(double encoder_lines) {
  return encoder_lines > 0.0 ? 2.0 * std::numbers::pi / (4.0 * encoder_lines) : 0.0;
}

Encoder::Encoder(const SensorParams& p) noexcept
    : q_rad_(encoder_count_rad(p.encoder_lines)), f_c_Hz_(p.speed_filter_Hz) {}

void Encoder::reset() noexcept {
  has_prev_ = false;
  prev_theta_meas_rad_ = 0.0;
  omega_filt_rad_per_s_ = 0.0;
}

EncoderSample Encoder::sample(double theta_rad, double omega_rad_per_s, double dt_s) noexcept {
  // floor, not truncation: a counter decrements on the first edge below zero as well.
  const double theta_m = q_rad_ > 0.0 ? std::floor(theta_rad / q_rad_) * q_rad_ : theta_rad;
  if (has_prev_ && !(dt_s > 0.0)) return {theta_m, omega_filt_rad_per_s_};

  double omega_raw = omega_rad_per_s;
  if (q_rad_ > 0.0) omega_raw = has_prev_ ? (theta_m - prev_theta_meas_rad_) / dt_s : 0.0;
  if (f_c_Hz_ > 0.0 && dt_s > 0.0) {
    // Exact discretisation of the first-order lag for a held input, so the pole stays right for
    // any sample period.
    const double a = 1.0 - std::exp(-2.0 * std::numbers::pi * f_c_Hz_ * dt_s);
    omega_filt_rad_per_s_ += a * (omega_raw - omega_filt_rad_per_s_);
  } else if (f_c_Hz_ <= 0.0) {
    omega_filt_rad_per_s_ = omega_raw;
  }
  has_prev_ = true;
  prev_theta_meas_rad_ = theta_m;
  return {theta_m, omega_filt_rad_per_s_};
}

double current_step_A(const SensorParams& p) noexcept {
  return p.adc_bits > 0.0 ? 2.0 * p.current_full_scale_A / std::exp2(p.adc_bits) : 0.0;
}

CurrentNoise::CurrentNoise(const SensorParams& p) noexcept
    : sd_A_(p.current_noise_A), state_(static_cast<unsigned long long>(p.noise_seed)) {}

double CurrentNoise::uniform() noexcept {
  // splitmix64: a full-period 64-bit sequence; the top 53 bits, offset by half a unit, lie in (0, 1).
  unsigned long long z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  z ^= z >> 31;
  return (static_cast<double>(z >> 11) + 0.5) * 0x1.0p-53;
}

double CurrentNoise::next_A() noexcept {
  if (has_spare_) {
    has_spare_ = false;
    return sd_A_ * spare_;
  }
  const double r = std::sqrt(-2.0 * std::log(uniform()));
  const double phi = 2.0 * std::numbers::pi * uniform();
  spare_ = r * std::sin(phi);
  has_spare_ = true;
  return sd_A_ * r * std::cos(phi);
}

double encoder_reading_scale(const SensorParams& p, double drive_encoder_lines) noexcept {
  const double dir = p.encoder_direction < 0.0 ? -1.0 : 1.0;
  if (p.encoder_lines <= 0.0 || drive_encoder_lines <= 0.0) return dir;
  return dir * p.encoder_lines / drive_encoder_lines;
}

double measure_current_A(const SensorParams& p, double i_A, double phase_offset_A) noexcept {
  const double x = i_A + p.current_offset_A + phase_offset_A;
  const double step = current_step_A(p);
  if (step <= 0.0) return x;
  // I_fs is a whole number of steps, so clamping after rounding stays on the ADC grid.
  return std::clamp(std::round(x / step) * step, -p.current_full_scale_A, p.current_full_scale_A);
}

}  // namespace smc::model
