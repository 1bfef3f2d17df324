#pragma once
// The drive of the virtual target smc-target: a TargetBackend over the closed-loop simulation
// (model::ClosedLoop). Desktop code: it may allocate (a ClosedLoop per run).
//
// Inputs: a base scenario (plant, inverter, sensors, load, sim settings), and per run the host's
//         ParamSet (gains, drive, reference, ident) and controller kind, which replace the scenario's.
// Outputs: per tick the 12 telemetry channels of telemetry_channels() (model::Sample fields, float).
// Behaviour: one position-controller tick of the simulation per tick() (a PIL run: one drive tick,
//         control::Drive alone, per PIL_SENSORS, answered at once); the run ends when the
//         scenario's duration is simulated (completed; an identification test, ident.test set: the
//         test's length, ident_duration_s), the state diverges (non_finite_state) or
//         the drive's watchdog trips (heartbeat_timeout).
//         The current-loop rate and the position divider are fixed by the base scenario (they define
//         the tick rate): writes that change them are refused with read_only.
#include <memory>
#include <string>
#include <vector>

#include "hardware/target/session.h"
#include "model/closed_loop.h"
#include "model/scenario.h"

namespace smc::app {

/// The sample columns sent as telemetry, in channel order (names as model/sample.h kSampleColumns).
inline constexpr const char* kTargetChannels[] = {"theta_ref", "theta",     "omega_ref", "omega",
                                                  "theta_err", "omega_err", "i_qse_ref", "i_qse",
                                                  "i_dse",     "s",         "v_dse",     "v_qse"};
inline constexpr std::size_t kTargetChannelCount = std::size(kTargetChannels);

/// The TELEMETRY_HEADER of smc-target (units from kSampleColumns, scale 1).
protocol::TelemetryHeader telemetry_channels();
/// The channel values of a sample, in kTargetChannels order, cast to float.
void sample_to_channels(const model::Sample& s, std::span<float> out);

class SimBackend final : public target::TargetBackend {
 public:
  /// `base` must be valid; its sim.output_divider is forced to 1 (one sample per tick), and its
  /// drive.est_* resolved (from the plant if sim.estimates_follow_plant) and then used as written:
  /// the estimates a run uses are those of its ParamSet, so a write that passes read-back is used.
  explicit SimBackend(model::Scenario base, const control::DriveLimits& limits = {});

  /// f_current_Hz / position_divider of the base scenario (5000 for the paper).
  double tick_Hz() const;
  const model::Scenario& base() const { return base_; }
  /// The parameters of the base scenario: the session's initial ParamSet.
  protocol::ParamSet initial_params() const;
  /// Problems found by the last refused begin_run (empty after a successful one).
  const std::vector<std::string>& last_errors() const { return last_errors_; }
  bool running() const { return loop_ != nullptr || pil_ != nullptr; }

  const protocol::TelemetryHeader& channels() const override { return header_; }
  protocol::ParamStatus check_write(protocol::ParamId id, double value) const override;
  protocol::CommandResult begin_run(const protocol::ParamSet& params, control::ControllerKind kind,
                                    const target::RunSetup& supervision) override;
  bool tick(std::span<float> channel_values, protocol::FaultCode& fault) override;
  bool post_gains(const control::ControllerGains& gains) override;
  void feed_watchdog() override;
  bool pil_submit(const protocol::PilSensors& sensors) override;
  bool pil_poll(protocol::PilCommand& command, protocol::FaultCode& fault) override;
  void stats(protocol::TargetStats& stats) const override;
  void end_run() override;

 private:
  class LastSample final : public model::SampleSink {
   public:
    void on_sample(const model::Sample& s) override {
      last = s;
      ++count;
    }
    model::Sample last{};
    long count = 0;
  };

  model::Scenario base_;
  control::DriveLimits limits_;  ///< the target's hard limits, fixed for the process
  protocol::TelemetryHeader header_;
  protocol::ParamId f_current_id_{};
  protocol::ParamId divider_id_{};
  std::unique_ptr<model::ClosedLoop> loop_;
  LastSample sink_;
  // A PIL run: the drive alone, on the host's readings (the scenario holds the reference table).
  model::Scenario pil_scenario_;
  control::ReferenceTable pil_table_{};
  std::unique_ptr<control::Drive> pil_;
  protocol::PilCommand pil_out_{};
  bool pil_ready_ = false;
  // The execution profile: wall time per tick in ns.
  std::uint64_t ticks_ = 0;
  std::uint32_t ns_last_ = 0, ns_max_ = 0;
  double ns_mean_ = 0.0;
  std::vector<std::string> last_errors_;
};

}  // namespace smc::app
