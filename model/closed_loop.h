#pragma once
// The closed-loop simulation: control::Drive (everything that runs on the drive: tick schedule,
// position controller, vector control, delays, watchdog) + the plant of model/ + its sensors and
// inverter. ClosedLoop::tick(), once per current-loop period Tc:
//
//   1. sensors: encoder on the drive's position ticks, current sensors every tick -> DriveSensors
//      (the installation's faults: per-phase offsets, the encoder's direction and the drive's count
//      conversion, the motor's phase order on the inverter - inverter.motor_phase_order acb turns
//      the voltage and current vectors between inverter and motor into their mirror images, q -> -q)
//   2. control::Drive::tick: position controller every N_pos ticks, current loops -> v* (stationary)
//   3. inverter: the command of the previous tick (one-sample computation delay) -> applied voltage
//   4. plant integration over Tc (exact discretisation, or RK4 / PWM segments)
//   5. one Sample per output tick, describing the instant the tick started (given a MetricsSink -
//      the run(MetricsSink&) / advance(MetricsSink&) overloads - only the fields it reads: MetricsSink::add)
//
// Inputs: a valid Scenario. Outputs: samples to a SampleSink, every field finite; a RunOutcome with
// the time and cause if the run stopped early (divergence: a plant state beyond its bounds, or a
// non-finite reference or sample value; stop request).
#include <array>
#include <atomic>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "control/drive.h"
#include "model/exp_stepper.h"
#include "model/plant_sim.h"
#include "model/sample.h"
#include "model/scenario.h"

namespace smc::model {

class MetricsSink;
struct ReferenceSamples;

struct RunOutcome {
  enum class End { completed, stopped, diverged, tripped } end = End::completed;
  double t_end_s = 0.0;
  std::optional<SimFault> fault;
  long position_ticks = 0;
};

/// A drive that runs elsewhere (processor-in-the-loop): the closed loop sends it each current-loop
/// tick's sensor readings and applies the command it returns, in place of its own drive's.
class RemoteDrive {
 public:
  struct Out {
    double v_ds_V = 0, v_qs_V = 0;  ///< voltage command, stationary frame
    double i_qse_ref_A = 0, s_rad_per_s = 0;
    double i_qse_A = 0, i_dse_A = 0, v_dse_V = 0, v_qse_V = 0;
    bool current_limited = false, voltage_limited = false;
  };
  /// One tick. false: the remote drive is gone or ended the run; `why` is a sentence for the user.
  virtual bool step(const control::DriveSensors& in, Out& out, std::string& why) = 0;

 protected:
  ~RemoteDrive() = default;
};

/// The i*_qse of each position tick from elsewhere than the drive's position controller: the
/// recorded commands of a run replayed for identification (identify/replay.h).
class CurrentCommandSource {
 public:
  /// The command of position tick `k` (0 is the run's first).
  virtual double i_qse_ref_A(long k) = 0;

 protected:
  ~CurrentCommandSource() = default;
};

/// The drive's configuration for a scenario (estimates resolved, delays, the reference table view
/// `table`, which must outlive the run; null unless the reference kind is table).
/// `limits`: the drive's hard limits (a target's; the default, infinite, changes nothing).
control::DriveConfig drive_config(const Scenario& s, const control::ReferenceTable* table,
                                  std::uint32_t watchdog_ticks = 0, std::uint32_t ramp_ticks = 50,
                                  const control::DriveLimits& limits = {});

class ClosedLoop {
 public:
  /// The scenario must be valid (validate_scenario() empty).
  /// `watchdog_ticks`/`ramp_ticks`: the drive's watchdog (position ticks; 0: off), for a target.
  /// `limits`: the drive's hard limits (a target's); a limit trip ends the run (End::tripped,
  /// drive().trip() says which).
  explicit ClosedLoop(const Scenario& scenario, std::uint32_t watchdog_ticks = 0,
                      std::uint32_t ramp_ticks = 50, const control::DriveLimits& limits = {});

  /// Runs to the end of the scenario, or until *stop becomes true (checked every position tick).
  RunOutcome run(SampleSink& sink, const std::atomic<bool>* stop = nullptr);
  /// The same for metrics alone: no Sample is built, MetricsSink::add() gets the fields it reads
  /// (the same metrics as run() with a MetricsSink as a SampleSink, in fewer instructions).
  RunOutcome run(MetricsSink& metrics, const std::atomic<bool>* stop = nullptr);

  /// Advances up to n position-controller ticks; returns false when the run is over.
  bool advance(long n, SampleSink& sink);
  bool advance(long n, MetricsSink& metrics);  ///< as run(MetricsSink&)

  /// The drive: a target posts gains and feeds its watchdog through it (Drive::post_gains,
  /// Drive::feed_watchdog); a tripped watchdog ends the run (RunOutcome::End::tripped).
  control::Drive& drive() { return drive_; }
  const control::Drive& drive() const { return drive_; }
  /// Processor-in-the-loop: from the next tick on, `remote` computes the commands (null: the local
  /// drive again). The local drive still runs alongside on the same readings and gives the samples
  /// their reference and measured position/speed; i*_qse, s, the synchronous-frame currents and
  /// voltages and the limit flags are the remote drive's. A failed step stops the run (End::stopped,
  /// with the reason as the fault).
  void set_remote_drive(RemoteDrive* remote) { remote_ = remote; }
  /// From the next position tick on, `source` gives i*_qse in place of the position controller
  /// (control::Drive::command_current; null: the controller again). The samples' i_qse_ref is it.
  void set_current_source(CurrentCommandSource* source) {
    current_source_ = source;
    if (!source) drive_.release_current_command();
  }
  /// Position-controller ticks done so far.
  long position_ticks() const { return tick_ / n_pos_; }

  double time_s() const { return t_start_s_ + static_cast<double>(tick_) * Tc_s_; }
  const PlantState<double>& plant_state() const { return x_; }
  const RunOutcome& outcome() const { return outcome_; }
  const Scenario& scenario() const { return sc_; }

 private:
  template <class Sink>
  bool advance_with(long n, Sink& sink);
  template <class Sink>
  RunOutcome run_with(Sink& sink, const std::atomic<bool>* stop);
  /// kPlain (plain_): the installation's corrections are identities and are left out.
  template <bool kRemote, bool kPlain, class Sink>
  void tick(Sink& sink);
  /// Ticks up to `end`; false when a divergence, a trip or a remote failure ended the run.
  template <bool kRemote, bool kPlain, class Sink>
  bool run_ticks(long end, Sink& sink);
  /// What the samples report of the drive this tick (the local drive's, or the remote's).
  struct DriveView {
    double i_qse_ref_A, s_rad_per_s, i_qse_A, i_dse_A, v_dse_V, v_qse_V;
    bool current_limited, voltage_limited;
  };
  template <bool kRemote>
  DriveView drive_view() const;
  /// The drive's command in the plant's precision.
  template <bool kRemote>
  control::DQ<double> command_V() const {
    if constexpr (kRemote) return {remote_out_.v_ds_V, remote_out_.v_qs_V};
    return {static_cast<double>(drive_.command().d), static_cast<double>(drive_.command().q)};
  }
  /// T_fric_N_m: friction at the current speed (used by the exact stepper).
  template <bool kPlain>
  void advance_plant(const control::DQ<double>& v_cmd, double T_load_N_m, double T_fric_N_m);
  void emit_sample(SampleSink& sink, double t, const PlantState<double>& x, const FrictionTerms<double>& fr,
                   const DriveView& dv, bool inverter_saturated);
  /// Records the first non-finite value of a sample (the run then ends at the next position tick).
  void note_nonfinite(double t, std::initializer_list<std::pair<const char*, double>> values);
  /// The fault of a non-finite reference or sample.
  SimFault nonfinite_fault() const;
  static std::uint32_t sample_flags(const DriveView& dv, bool inverter_saturated, double t);

  Scenario sc_;
  control::Drive drive_;
  PlantConstants<double> pc_;
  std::unique_ptr<ExpStepper> exp_;
  ExpStepper::Factors exp_factors_{};  ///< exp_->factors(pc_), formed once
  double T_e_N_m_ = 0.0;               ///< with exp_: the air-gap torque of x_ (the last step's)
  Encoder encoder_;
  CurrentNoise current_noise_;
  FrictionCoefficients<double> fric_{};
  double Tc_s_;
  double T_pos_s_ = 0.0;  ///< position-controller period, Tc * N_pos
  long n_pos_;
  long n_out_;
  long ticks_total_;
  double t_start_s_;

  long tick_ = 0;
  long out_phase_ = 0;  ///< tick_ modulo n_out_
  PlantState<double> x_{};
  EncoderSample enc_{};  ///< the encoder's last sample (taken on the drive's position ticks)
  control::ReferenceTable table_view_{};
  std::shared_ptr<const ReferenceSamples> reference_;  ///< the run's reference, shared (closed_loop.cpp)
  bool inverter_saturated_ = false;
  bool ideal_current_sensors_ = true;
  bool ideal_encoder_ = true;
  double enc_scale_ = 1.0;    ///< the drive's reading of the encoder (sensors::encoder_reading_scale)
  double wiring_sign_ = 1.0;  ///< -1: the motor's phases b and c swapped on the inverter (acb)
  /// Ideal sensors and installation (encoder read as it counts, phases abc) and a plain drive
  /// (control::Drive::plain()): with no current source, the tick without the sensor models and the
  /// corrections, decided once per run (per advance for the current source, which may be set later).
  bool plain_ = false;
  long delay_ticks_ = 1;
  bool load_active_ = false;           ///< load_has_torque(): else T_load is 0 without the call
  InverterMode inverter_mode_ = InverterMode::average;  ///< decoded once (not per tick)
  double v_limit_V_ = 0.0;             ///< the average inverter's linear limit (V_dc fixed for the run)
  RunOutcome outcome_;
  bool done_ = false;
  RemoteDrive* remote_ = nullptr;
  CurrentCommandSource* current_source_ = nullptr;
  RemoteDrive::Out remote_out_{};    ///< the remote drive's last answer (its command is applied next)
  const char* bad_field_ = nullptr;  ///< the first non-finite sample field (null: none so far)
  double bad_value_ = 0.0, bad_t_s_ = 0.0;
};

}  // namespace smc::model
