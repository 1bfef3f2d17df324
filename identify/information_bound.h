#pragma once
// The information bound of the fit (issue 11, section 5): how well the parameters can be known at
// the sensors' noise, whatever the estimator.
//
// Inputs: a recording's scenario (its sensors: encoder lines, ADC bits and full scale; its drive's
//   current-loop gain), configured white noise per channel, and at the fit's solution the
//   sensitivities d(channel)/d(parameter) of the replay (replay.h) with the residuals.
// Outputs: the noise model per channel (standard deviation, or why the channel adds no information
//   of its own), and the Cramer-Rao lower bound Cov >= F^-1 of the fitted parameters, with
//   F = sum over runs, counted channels c and rows k of  J_ck^T J_ck / (sd_c^2 tau_c).
// The noise model (each channel's error as that channel carries it):
//   theta      the encoder's quantisation, q = 2 pi / (4 lines): sd^2 = q^2/12, plus configured noise;
//   omega      with lines > 0 the drive's speed is the difference of the counted angle (filtered or
//              not): a function of theta's data, so it adds nothing to theta's information and is not
//              counted (counting it would count the same errors twice); with an ideal encoder only its
//              configured noise;
//   i_dse/qse  the ADC's step D = 2 I_fs / 2^bits on each phase (variance D^2/12) and the sensors'
//              white noise sensors.current_noise_A (sd_n), through the three-phase Clarke transform
//              and the rotation: sd^2 = (2/3) (D^2/12 + sd_n^2), plus configured;
//   v_dse/qse  the drive's commands, no sensor of their own: they carry the current sensors' error
//              through the current loop's proportional gain, sd = Kp sd_i (plus configured); treated as
//              independent of the currents' (the loop's integral and delay decorrelate them in part).
// Assumptions: quantisation errors are white and uniform (true when the signal crosses many steps
//   between samples: a shaft at rest or a held current keeps one error, and the bound is then
//   optimistic); only measurement noise (noise the loops feed back into the plant is not modelled);
//   the sensitivities at the solution (the model is locally linear). tau_c = 1 is the bound asked for
//   (white errors); the correlated variant takes tau_c from the residuals' autocorrelation at the
//   solution, tau = 1 + 2 sum_k (1 - k/L) rho_k (Bartlett window, lags up to the first rho_k <= 0),
//   which is the low-frequency noise power over the variance: right for correlated errors when the
//   sensitivities vary slowly over the correlation time; taken >= 1.
#include <array>
#include <span>
#include <string>

#include "identify/recorded_run.h"

namespace smc::identify {

struct ChannelNoise {
  double sd = 0;         ///< white-noise standard deviation in the channel's unit
  bool counted = false;  ///< the channel enters the bound (sd > 0 and information of its own)
  std::string what;      ///< what sd is made of, or why the channel is not counted
};
using NoiseModel = std::array<ChannelNoise, kFitChannelCount>;

/// The noise model of a recording run with `s` (see the header comment); `configured_sd` per channel
/// is added in quadrature (0: none).
NoiseModel sensor_noise(const model::Scenario& s, const std::array<double, kFitChannelCount>& configured_sd);

/// tau of a residual series (1 for white errors; see the header comment).
double integrated_autocorrelation(std::span<const double> r);

}  // namespace smc::identify
