#pragma once
// The closed-loop simulation: the plant of model/ wired to the drive code of control/.
// The whole tick schedule is written down in ClosedLoop::tick(), once per current-loop period Tc:
//
//   1. every N_pos ticks: sensors (encoder) -> reference -> position/speed controller -> i*_qse
//   2. current sensors -> indirect field orientation + PI current loops -> v* (stationary frame)
//   3. inverter: the command of the previous tick (one-sample computation delay) -> applied voltage
//   4. plant integration over Tc (exact discretisation, or RK4 / PWM segments)
//   5. one Sample per output tick, describing the instant the tick started (a plain MetricsSink as
//      the sink gets only the fields it reads: MetricsSink::add)
//
// Inputs: a valid Scenario. Outputs: samples to a SampleSink; a RunOutcome with the time and cause
// if the run stopped early (divergence, stop request).
#include <array>
#include <atomic>
#include <memory>
#include <optional>
#include <string>

#include "control/position_controller.h"
#include "control/vector_control.h"
#include "model/exp_stepper.h"
#include "model/plant_sim.h"
#include "model/sample.h"
#include "model/scenario.h"

namespace smc::model {

class MetricsSink;

struct RunOutcome {
  enum class End { completed, stopped, diverged } end = End::completed;
  double t_end_s = 0.0;
  std::optional<SimFault> fault;
  long position_ticks = 0;
};

class ClosedLoop {
 public:
  /// The scenario must be valid (validate_scenario() empty).
  explicit ClosedLoop(const Scenario& scenario);

  /// Runs to the end of the scenario, or until *stop becomes true (checked every position tick).
  RunOutcome run(SampleSink& sink, const std::atomic<bool>* stop = nullptr);

  /// Advances up to n position-controller ticks; returns false when the run is over.
  bool advance(long n, SampleSink& sink);

  /// New controller gains from the next position tick on (a target applying a write between ticks).
  /// The gains must be valid (control::controller_gain_table()); the controller state is kept.
  void set_gains(const control::ControllerGains& gains) { sc_.gains = gains; }
  /// Multiplies the controller's i*_qse from the next position tick on (1: normal, 0: no torque);
  /// a target's watchdog ramps it down. Clamped to [0, 1].
  void set_command_scale(double k) { command_scale_ = k < 0.0 ? 0.0 : (k > 1.0 ? 1.0 : k); }
  double command_scale() const { return command_scale_; }
  /// Position-controller ticks done so far.
  long position_ticks() const { return tick_ / n_pos_; }

  double time_s() const { return t_start_s_ + static_cast<double>(tick_) * Tc_s_; }
  const PlantState<double>& plant_state() const { return x_; }
  const RunOutcome& outcome() const { return outcome_; }
  const Scenario& scenario() const { return sc_; }

 private:
  void tick(SampleSink& sink);
  /// T_fric_N_m: friction at the current speed (used by the exact stepper).
  void advance_plant(const control::DQ<double>& v_cmd, double T_load_N_m, double T_fric_N_m);
  void emit_sample(SampleSink& sink, double t, const PlantState<double>& x,
                   const control::VectorControlOut& vout, const FrictionTerms<double>& fr,
                   bool inverter_saturated);
  std::uint32_t sample_flags(const control::VectorControlOut& vout, bool inverter_saturated, double t) const;
  void initialise();

  Scenario sc_;
  control::DriveParams drive_;
  control::CurrentLoopGains gains_{};
  PlantConstants<double> pc_;
  std::unique_ptr<ExpStepper> exp_;
  Encoder encoder_;
  FrictionCoefficients<double> fric_{};
  double Tc_s_;
  double T_pos_s_ = 0.0;  ///< position-controller period, Tc * N_pos
  long n_pos_;
  long n_out_;
  long ticks_total_;
  double t_start_s_;

  long tick_ = 0;
  long pos_phase_ = 0;  ///< tick_ modulo n_pos_
  long out_phase_ = 0;  ///< tick_ modulo n_out_
  PlantState<double> x_{};
  control::PositionControllerState pc_state_{};
  control::VectorControlState vc_state_{};
  control::PositionControllerOut pc_out_{};
  EncoderSample enc_{};
  control::ReferenceSample ref_{};
  control::ReferenceTable table_view_{};
  control::DQ<double> v_pending_{0.0, 0.0};  ///< computed last tick, applied this tick
  bool inverter_saturated_ = false;
  bool ideal_current_sensors_ = true;
  long delay_ticks_ = 1;
  std::size_t meas_delay_ = 0;
  std::array<EncoderSample, 16> meas_fifo_{};
  std::size_t meas_pos_ = 0;
  RunOutcome outcome_;
  bool done_ = false;
  double command_scale_ = 1.0;
  MetricsSink* metrics_only_ = nullptr;  ///< the sink of this advance() when it is a plain MetricsSink
};

}  // namespace smc::model
