#pragma once
// The before/after comparison (issue 11, "Done when"): does the identified plant predict a recorded
// run better than the plant the scenario had?
//
// Inputs: a RecordedRun (any run: its scenario's reference, controller and drive estimates, as the
//   drive ran it), the plant before (the scenario's, e.g. the paper's) and after (identified), and
//   the configured noise (as for the information bound).
// Outputs: per channel theta_err and i_qse, the RMS of simulation - recording at the recording's rows
//   with each plant, and the recording's sensor noise (information_bound.h: q/sqrt(12) for theta,
//   the ADC's for i_qse). The ratio after / noise says whether what is left is the sensors' error.
// Algorithm: model::ClosedLoop of the recording's scenario - its own reference and controller, not
//   the recorded current (that is the fit's replay) - with the drive's estimates held as the drive had
//   them and the sensors as the scenario gives them (quantised when it says so), once with each
//   plant. theta_err = theta - theta_ref with the same reference, so its difference is theta's.
//   In closed loop the sensors' error does not stay q/sqrt(12): the controller acts on it, and a
//   quantised loop makes another run of any imperceptible change. The noise floor is therefore also
//   measured: the RMS between the simulation after and the same simulation with the quantisation
//   realised differently (the ADC grid shifted by half a step; without an ADC, J changed by 1e-6).
//   A plant that is right leaves a difference from the recording at about that floor.
#include <string>
#include <variant>
#include <vector>

#include "identify/information_bound.h"
#include "identify/recorded_run.h"

namespace smc::identify {

struct ValidationChannel {
  std::string channel;  ///< "theta_err", "i_qse"
  double rms_before = 0, rms_after = 0;
  double noise_sd = 0;     ///< the recording's sensor noise in the channel (0: ideal sensors)
  double noise_floor = 0;  ///< RMS between two realisations of the quantisation (see the header comment)
  double recorded_rms = 0;
};

struct Validation {
  std::string recording;
  std::size_t rows = 0;
  std::vector<ValidationChannel> channels;
  std::vector<std::string> notes;  ///< e.g. a simulation that diverged (time and cause)
};

/// Both simulations of `run` and their differences from it; an error when the recording has neither
/// theta nor i_qse.
std::variant<Validation, std::string> validate_run(const RecordedRun& run, const model::PlantParams& before,
                                                   const model::PlantParams& after,
                                                   const std::array<double, kFitChannelCount>& configured_sd);

/// validation.json: {"format": "smc-workbench-validation", "version": 1, "runs": [{"recording",
/// "rows", "channels": {name: {"rms_before", "rms_after", "noise_sd", "noise_floor", "recorded_rms"}},
/// "notes"}]}.
std::string validation_json(const std::vector<Validation>& v);

}  // namespace smc::identify
