#include "identify/information_bound.h"

#include <algorithm>
#include <cmath>

#include "control/vector_control.h"
#include "io/csv.h"
#include "model/sensors.h"

namespace smc::identify {

NoiseModel sensor_noise(const model::Scenario& s, const std::array<double, kFitChannelCount>& configured_sd) {
  NoiseModel m;
  const auto with = [&](std::size_t c, double quantisation_var, std::string what) {
    const double extra = configured_sd[c];
    m[c].sd = std::sqrt(quantisation_var + extra * extra);
    m[c].counted = m[c].sd > 0;
    if (extra > 0)
      what += (what.empty() ? "" : " + ") + std::string("configured ") + io::format_number(extra, 3);
    m[c].what = m[c].counted ? what : "ideal sensor and no configured noise: not counted";
  };
  const double q = model::encoder_count_rad(s.sensors.encoder_lines);
  with(0, q * q / 12.0, q > 0 ? "encoder count q^2/12" : "");
  if (q > 0) {
    m[1].what = "the difference of the counted angle: no information of its own beyond theta's, not counted";
  } else {
    with(1, 0.0, "");
  }
  const double D = model::current_step_A(s.sensors);
  const double sn = s.sensors.current_noise_A;  // the sensors' white noise, before the ADC
  const double var_i = 2.0 / 3.0 * (D * D / 12.0 + sn * sn);
  const char* what_i = D > 0 && sn > 0 ? "ADC step and sensor noise (2/3) (D^2/12 + sd^2)"
                       : D > 0         ? "ADC step (2/3) D^2/12"
                       : sn > 0        ? "sensor noise (2/3) sd^2"
                                       : "";
  with(2, var_i, what_i);
  with(3, var_i, what_i);
  const double Kp = static_cast<double>(control::derive_current_loop(s.drive).Kp_V_per_A);
  const bool noisy_i = D > 0 || sn > 0;
  with(4, Kp * Kp * var_i, noisy_i ? "current loop Kp x current noise" : "");
  with(5, Kp * Kp * var_i, noisy_i ? "current loop Kp x current noise" : "");
  return m;
}

double integrated_autocorrelation(std::span<const double> r) {
  const std::size_t n = r.size();
  if (n < 20) return 1.0;
  double mean = 0;
  for (const double x : r) mean += x;
  mean /= static_cast<double>(n);
  double c0 = 0;
  for (const double x : r) c0 += (x - mean) * (x - mean);
  if (!(c0 > 0)) return 1.0;
  const std::size_t L = std::min<std::size_t>(n / 4, 2000);
  double tau = 1.0;
  for (std::size_t k = 1; k < L; ++k) {
    double ck = 0;
    for (std::size_t i = k; i < n; ++i) ck += (r[i] - mean) * (r[i - k] - mean);
    const double rho = ck / c0;
    if (rho <= 0) break;
    tau += 2.0 * (1.0 - static_cast<double>(k) / static_cast<double>(L)) * rho;
  }
  return std::max(tau, 1.0);
}

}  // namespace smc::identify
