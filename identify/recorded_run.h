#pragma once
// A recorded run as the identification reads it: what the drive applied (i*_qse per position tick)
// and what it measured (the fit's channels), with the scenario the drive ran.
//
// Inputs: a simulator run folder (samples.csv + run.json, `smc-sim run`), a hardware recording
//   (recording.csv, `smc-link run` or the Target panel; format 1 or 2, hardware/telemetry_recorder.h)
//   with its scenario given, or samples in memory. Column headers are "name [unit]" as
//   model::kSampleColumns names them; other columns ("tick", "s", ...) are ignored.
// Outputs: RecordedRun - per row its position tick k (t = t_start + k T_pos, rows may be decimated
//   or have gaps), the recorded i*_qse, and each fit channel (NaN where the file has no column).
//   The scenario's drive estimates are resolved (model::effective_drive) and held: they are what
//   the drive used, whatever plant the fit tries.
// Errors name the file, and the line or the column.
#include <array>
#include <string>
#include <variant>
#include <vector>

#include "model/sample.h"
#include "model/scenario.h"

namespace smc::identify {

/// The measured channels the fit compares, in this order (model::kSampleColumns names).
inline constexpr const char* kFitChannels[] = {"theta", "omega", "i_dse", "i_qse", "v_dse", "v_qse"};
inline constexpr std::size_t kFitChannelCount = std::size(kFitChannels);
/// The Sample field of each fit channel.
inline constexpr double model::Sample::*kFitFields[kFitChannelCount] = {
    &model::Sample::theta_rad, &model::Sample::omega_rad_per_s, &model::Sample::i_dse_A,
    &model::Sample::i_qse_A,   &model::Sample::v_dse_V,         &model::Sample::v_qse_V};

struct RecordedRun {
  std::string name;          ///< the file (or a caller's label), for messages
  model::Scenario scenario;  ///< what the drive ran: estimates resolved, estimates_follow_plant = 0
  model::Scenario as_given;  ///< the same scenario as the file or the caller gave it
  std::vector<long> tick;    ///< each row's position tick from the run's start, increasing
  std::vector<double> i_qse_ref_A;
  std::array<std::vector<double>, kFitChannelCount> measured;  ///< [channel][row]
  std::array<bool, kFitChannelCount> has{};                    ///< the channel is in the file
  bool has_gaps = false;  ///< rows are not every position tick (decimated, or frames lost)

  std::size_t rows() const { return tick.size(); }
  /// Largest |omega| recorded (without the channel: of the angle's steps; 0 without either).
  double max_abs_omega() const;
};

/// The scenario a recording was run with, held for the fit (estimates resolved).
model::Scenario scenario_for_replay(model::Scenario s);

/// A run from samples (e.g. model::RecorderSink's), one per output tick of `scenario`.
RecordedRun recorded_run_from_samples(std::string name, const model::Scenario& scenario,
                                      const std::vector<model::Sample>& samples);

/// Parses a CSV recording's text; `scenario` is what it was run with.
std::variant<RecordedRun, std::string> parse_recorded_run(std::string name, std::string_view csv_text,
                                                          const model::Scenario& scenario);

/// A recording from disk: PATH is a folder (samples.csv or recording.csv inside) or a CSV file. The
/// scenario: `scenario` if given, else the "scenario" of run.json beside the CSV (smc-sim run's).
std::variant<RecordedRun, std::string> load_recorded_run(const std::string& path,
                                                         const model::Scenario* scenario);

}  // namespace smc::identify
