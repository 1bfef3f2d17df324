#pragma once
// The firmware's drive: control::Drive in the control interrupt, with either the on-target plant
// (model/embedded_plant.h: the sixth-order machine with core loss, friction and the load condition,
// in single precision, stepped once per tick) or the host's readings (processor-in-the-loop), and
// the session's TargetBackend in the main loop.
//
// The interrupt-vs-main-loop rule, in this class:
//   * control_tick() runs in the control interrupt (10 kHz); everything else in the main loop.
//   * They share only: SpscQueue rings (samples out, PIL readings in, PIL commands out), the drive's
//     gain mailbox and watchdog counter (control::Drive::post_gains / feed_watchdog), relaxed atomic
//     counters of the execution profile, and run_active_.
//   * run_active_ hands the run state (drive, plant, tick counters) over: the main loop writes it only
//     while run_active_ is false (begin_run, before setting it); the interrupt only while it is true.
//     On a single core the interrupt preempts the main loop, never the other way round, so clearing
//     run_active_ (end_run) takes the state back at once. Nothing the interrupt waits on.
// Inputs: the session's calls; per tick, the plant (own_plant) or one PilSensors (pil).
// Outputs: one Record per position tick (the 12 telemetry channels, and the run's end on its last);
//   PilCommands; the execution profile (stats()).
#include <atomic>
#include <cstdint>

#include "control/drive.h"
#include "hardware/firmware/app/channels.h"
#include "hardware/firmware/spsc_queue.h"
#include "hardware/target/session.h"
#include "model/embedded_plant.h"

namespace smc::fw {

/// The hard limits of this firmware (control/drive_limits.h), fixed at build: never writable over the
/// link. The paper machine: i*_dse 8.8 A and i*_qse up to 15 A make |i*| 17.4 A; V_dc/sqrt(3) = 173 V.
inline constexpr float kLimitCurrentA = 20.0f;       ///< current command vector
inline constexpr float kLimitCurrentTripA = 25.0f;   ///< measured current trip
inline constexpr float kLimitVoltageV = 200.0f;      ///< voltage command vector
inline constexpr float kLimitSpeedRadPerS = 200.0f;  ///< measured speed trip
inline constexpr float kLimitTravelRad = 50.0f;      ///< measured angle trip beyond +-this
inline constexpr double kLimitRunS = 600.0;          ///< a run's longest duration (position ticks)

class DriveBackend final : public target::TargetBackend {
 public:
  /// The firmware's fixed rates (writes that change f_current_Hz or position_divider are read_only).
  DriveBackend(std::uint32_t f_current_Hz, std::uint32_t position_divider) noexcept;

  /// Main loop, once at start: the plant of the load condition (builds its step table: slow, ~0.1 s)
  /// and the length of an own-plant run. False when the plant cannot be set up.
  bool setup(const model::LoadParams& load, double duration_s) noexcept;

  // --- The control interrupt.
  void control_tick() noexcept;

  // --- The main loop (target::TargetBackend).
  const protocol::TelemetryHeader& channels() const noexcept override { return header_; }
  protocol::ParamStatus check_write(protocol::ParamId id, double value) const noexcept override;
  protocol::CommandResult begin_run(const protocol::ParamSet& params, control::ControllerKind kind,
                                    const target::RunSetup& setup) noexcept override;
  bool tick(std::span<float> channel_values, protocol::FaultCode& fault) noexcept override;
  bool post_gains(const control::ControllerGains& gains) noexcept override {
    return drive_.post_gains(gains);
  }
  void feed_watchdog() noexcept override { drive_.feed_watchdog(); }
  bool pil_submit(const protocol::PilSensors& sensors) noexcept override { return pil_in_.push(sensors); }
  bool pil_poll(protocol::PilCommand& command, protocol::FaultCode& fault) noexcept override;
  void stats(protocol::TargetStats& stats) const noexcept override;
  void end_run() noexcept override { run_active_.store(false, std::memory_order_release); }

  /// A sample of an own-plant run is waiting (the main loop then calls the session's on_tick).
  bool sample_ready() const noexcept { return !samples_.empty(); }

 private:
  struct Record {
    float values[kTelemetryChannelCount];
    protocol::FaultCode fault;  ///< with last: the run's end
    bool last;
  };
  void plant_tick() noexcept;
  bool pil_tick() noexcept;  ///< false: no readings waited
  void capture(Record& r) const noexcept;
  void profile(std::uint32_t entry, std::uint32_t cost, bool worked) noexcept;

  protocol::TelemetryHeader header_;
  protocol::ParamId f_current_id_{}, divider_id_{};
  double f_current_Hz_, position_divider_;

  // Run state: see the hand-over rule above.
  control::Drive drive_;
  model::EmbeddedPlant<float> plant_;
  model::LoadParams load_{};
  protocol::RunMode mode_ = protocol::RunMode::own_plant;
  float Tc_s_ = 1e-4f, t_start_s_ = 0.0f;
  double duration_s_ = 2.0;
  std::uint32_t tick_ = 0, ticks_total_ = 0;
  Record pending_{};  ///< the sample of the current position period, sent at its end
  bool done_ = false;
  std::atomic<bool> run_active_{false};

  SpscQueue<Record, 256> samples_;  ///< interrupt -> main loop, ~51 ms at 5 kHz
  SpscQueue<protocol::PilSensors, 2> pil_in_;
  SpscQueue<protocol::PilCommand, 2> pil_out_;
  std::uint32_t samples_lost_ = 0;  ///< ring full (the main loop fell 51 ms behind)

  // Execution profile (written by the interrupt, read by the main loop).
  std::atomic<std::uint32_t> cost_last_{0}, cost_max_{0}, cost_mean_{0}, overruns_{0}, jitter_max_{0};
  std::uint32_t prev_entry_ = 0;
  bool have_entry_ = false;
  float cost_mean_f_ = 0.0f;
  std::uint32_t cost_count_ = 0;
  std::uint32_t period_cycles_ = 0;
};

}  // namespace smc::fw
