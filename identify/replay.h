#pragma once
// The replay of a recorded run on a candidate plant: the output-error model of the fit.
//
// Inputs: a RecordedRun (its scenario: drive with the estimates it used, sensors, inverter, load,
//   rates) and the plant parameters to try.
// Outputs: the fit channels (theta, omega, i_dse, i_qse, v_dse, v_qse) at the recording's rows.
// Algorithm: model::ClosedLoop of the scenario with the candidate plant, its drive's i*_qse from the
//   recording (ClosedLoop::set_current_source -> control::Drive::command_current, held between
//   recorded rows) in place of the position controller; everything else - field orientation from
//   the drive's estimates, the current loops, the delays, the inverter, the sensors (without their
//   quantisation and noise: encoder lines, ADC bits and current noise are noise to the fit) - is the code
//   that ran. An identification test's recording (scenario.ident.test != none) is replayed with the drive's
//   test schedule (control/ident_sequence.h) for i*_dse and the recorded i*_qse (the no_load test's speed
//   loop acted on the measured, quantised speed, which the replay does not see). With the recording's own
//   plant a simulated recording is reproduced exactly.
#include <array>
#include <string>
#include <vector>

#include "identify/recorded_run.h"

namespace smc::identify {

using ChannelData = std::array<std::vector<double>, kFitChannelCount>;  ///< [channel][row]

/// false with `why` (time and cause) when the replay diverged; `out` then holds what was reached.
bool replay_run(const RecordedRun& run, const model::PlantParams& plant, ChannelData& out, std::string& why);

}  // namespace smc::identify
