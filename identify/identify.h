#pragma once
// Identification of the plant from recorded runs: an output-error fit of the project's plant model.
//
// Inputs: one or more RecordedRun (each with the scenario it ran), the plant to start from (the
//   first run's; with a dc identification test among the runs, Rs starts at dv/di of its two
//   levels), and the keys to fit (plant table keys, "plant.R_r_Ohm" or "R_r_Ohm").
// Outputs: IdentifyResult - each fitted key's value and standard error, the correlation matrix, the
//   residual RMS per run and channel, the final plant, notes on what was tied or held, and the
//   solver's summary; or an error sentence (bad keys, data that cannot identify a key).
// Algorithm: each run is replayed (replay.h) on the candidate plant, residuals r = (sim - meas)/s_c
//   per row and channel c, s_c a per-run channel scale; bounded nonlinear least squares (Ceres,
//   Levenberg-Marquardt, dense QR, forward-difference Jacobian) with a Huber loss at 3 s_c, on the
//   parameters scaled by their start values, bounded to [start/20, start*20] within the plant
//   table's range (friction terms from 0). Two passes: s_c = the channel's RMS first (a relative
//   output error), then s_c = its RMS residual after pass 1 (each channel weighted by its own noise:
//   the maximum-likelihood weighting for independent Gaussian errors). Before them, when J or
//   friction is fitted, a pass 0 fits those keys alone on theta and omega of the runs that turn
//   (the electrical channels of a rotating run through a dead-time inverter are smooth in J only
//   once the replay's angle agrees; see identify.cpp).
//   Uncertainty: Cov = sigma^2 (J^T J)^-1 at the solution, J without the loss, sigma^2 = |r|^2/(m-n);
//   standard error sqrt(Cov_kk), correlation Cov_ij / sqrt(Cov_ii Cov_jj). Consecutive samples'
//   errors are correlated in practice, so these are lower bounds of the true uncertainty.
//   The information bound (information_bound.h): the Cramer-Rao bound from the same Jacobian with
//   the sensors' noise model in place of the fit's weights.
// Not identifiable from terminal data, so tied or held:
//   - the leakage split: fitting L_ls_H moves L_lr_H with it at the start's ratio Llr/Lls (fitting
//     L_lr_H is refused);
//   - R_r_Ohm is the rotor's own resistance; the referred RrEXT (N^2 RrEXT, when connected) is held;
//   - R_c_Ohm (core loss) is held unless fitted (it needs a no-load run at speed);
//   - J_kg_m2 and the friction terms need motion: a run whose speed never left zero cannot give them.
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "identify/information_bound.h"
#include "identify/recorded_run.h"
#include "identify/replay.h"

namespace smc::identify {

/// One solver iteration, for a caller's progress display.
struct FitProgress {
  int pass = 1;       ///< 0 (mechanical keys on angle and speed), 1, or 2 (the reweighted pass)
  int iteration = 0;  ///< within the pass
  double cost = 0;    ///< the solver's cost (half the weighted, robustified sum of squares)
};

struct IdentifyOptions {
  std::vector<std::string> fit;  ///< keys; empty: kDefaultFit
  int max_iterations = 40;       ///< per pass
  bool reweight = true;          ///< the second pass (channel weights from pass 1's residuals)
  /// Called after each solver iteration (on the fitting thread); returning false ends the fit, which
  /// then returns the error kFitCancelled.
  std::function<bool(const FitProgress&)> progress;
  /// White measurement noise per channel (kFitChannels order, the channel's unit) beyond the sensors'
  /// quantisation, e.g. from a data sheet: it enters the information bound.
  std::array<double, kFitChannelCount> configured_noise_sd{};
};

inline constexpr const char* kFitCancelled = "the fit was cancelled";

inline constexpr const char* kDefaultFit[] = {"R_s_Ohm", "L_ls_H", "L_m_H", "R_r_Ohm", "J_kg_m2"};

struct FittedParam {
  std::string key;   ///< "plant.R_r_Ohm"
  std::string unit;  ///< "Ohm"
  double initial = 0, value = 0, standard_error = 0, lower = 0, upper = 0;
  bool at_bound = false;  ///< the solution lies on a bound (its standard error then means little)
  /// The Cramer-Rao lower bound of the standard deviation relative to |value| (information_bound.h),
  /// with white sensor errors and with the residuals' autocorrelation; NaN when not computed.
  double crlb_relative = std::nan(""), crlb_correlated_relative = std::nan("");
};

struct ChannelResidual {
  std::string channel;
  double rms = 0;          ///< RMS of sim - meas, in the channel's unit
  double initial_rms = 0;  ///< the same with the start plant
  double measured_rms = 0;
  ChannelNoise noise;  ///< the channel's noise model (information_bound.h)
  double tau = 1;      ///< the residuals' integrated autocorrelation at the solution
};

struct RunResidual {
  std::string name;
  std::size_t rows = 0;
  std::vector<ChannelResidual> channels;
};

struct IdentifyResult {
  std::vector<FittedParam> params;
  std::vector<std::vector<double>> correlation;  ///< params x params
  std::vector<RunResidual> runs;
  model::PlantParams plant;        ///< the start with the fitted values (and the tied ones)
  std::vector<std::string> notes;  ///< what was tied or held, and warnings
  double sigma = 0;                ///< RMS of the weighted residuals (1 = as the weights expect)
  int iterations = 0;
  std::string termination;  ///< the solver's summary line
  double wall_s = 0;
  std::string crlb_note;  ///< why no bound was computed (empty when it was)
};

/// The fit (see the header comment). An error when a key is unknown, not fittable or cannot be
/// identified from the runs, or the data are too few.
std::variant<IdentifyResult, std::string> identify_plant(const std::vector<RecordedRun>& runs,
                                                         const model::PlantParams& start,
                                                         const IdentifyOptions& options);

/// The refusal of the first key of `keys` that cannot be fitted (not a plant key, a whole number,
/// the leakage split, RrEXT, named twice, infinite at `start`), as identify_plant() gives it; none
/// when every key may be fitted (the data may still refuse one: speed never left zero, ...).
std::optional<std::string> check_fit_keys(const std::vector<std::string>& keys,
                                          const model::PlantParams& start);

/// The scenario of identification test `test` on `base`'s drive and machine: ident.test set, the
/// run as long as the test, and the dc and ac tests (at rest) started without flux.
model::Scenario ident_test_scenario(const model::Scenario& base, control::IdentTest test);
/// The run of `s` on another machine: the drive keeps the estimates `s` gives it (resolved); the
/// plant, inverter and sensors are `machine`'s (a simulated stand-in for the user's drive and motor,
/// unknown to the fit).
model::Scenario on_machine(const model::Scenario& s, const model::Scenario& machine);

/// `base` with the identified plant, and drive.est_* set from it (model::effective_drive's rule:
/// the estimates the controller then uses, and its current-loop gains derived from them).
model::Scenario identified_scenario(const model::Scenario& base, const IdentifyResult& r);

/// identified.json: {"format": "smc-workbench-identification", "version": 1, "parameters": {key:
/// {"value", "standard_error", "initial", "unit", "lower", "upper", "at_bound", "crlb",
/// "crlb_correlated"}} (the bounds relative to |value|, null when not computed), "correlation":
/// {"keys", "matrix"}, "residual_rms": [per run: {"recording", "rows", channel: {"rms",
/// "initial_rms", "measured_rms", "noise_sd", "noise", "counted", "tau"}}], "sigma", "notes",
/// "solver": {...}}.
std::string identified_json(const IdentifyResult& r);

/// A run's residuals for plotting: t [s], then per fit channel <c>_meas, <c>_sim, <c>_res.
std::string residuals_csv(const RecordedRun& run, const model::PlantParams& plant);

}  // namespace smc::identify
