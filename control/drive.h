#pragma once
// The drive: everything that runs on a drive's processor each current-loop tick, without a plant.
// The desktop simulation (model::ClosedLoop), the virtual target and the firmware run this object.
//
// Inputs per tick (DriveSensors): the measured stator currents in the stationary frame (the Clarke
//   transform of the phase currents, transforms.h), the measured shaft angle and speed (read on
//   position ticks only), the DC-link voltage.
// Outputs per tick: the stationary-frame voltage command v*_dqs for the inverter, and the drive's
//   telemetry (reference, the measurements as used, i*_qse, s, synchronous-frame currents and
//   voltages, limit flags) through the accessors.
// Schedule, one tick() per current-loop period Tc = 1/f_i, at t = t_start + k Tc:
//   1. every N_pos-th tick (a position tick): staged gains are taken (all at once, at this
//      boundary), the watchdog is checked (without feed_watchdog() for watchdog_ticks position
//      ticks, i*_qse is ramped to zero over ramp_ticks position ticks, then the drive trips), the
//      measured angle and speed pass the measurement-delay FIFO, the reference is evaluated at t and
//      the position controller gives i*_qse (position_controller.h);
//   2. indirect field orientation + synchronous-frame PI current loops give v*_dqs, with the
//      delay compensation of the inverse-Park angle (vector_control.h);
//   3. the command is held for the inverter: a target writes it to the PWM at the next period
//      boundary (the one-tick computation delay, which delay_compensation in DriveParams assumes);
//      a simulation applies it after 0 or 1 periods (sim.computation_delay_ticks), the drive does
//      not know which.
// Concurrency on a target: tick() runs in the control interrupt; post_gains() and feed_watchdog()
//   may be called from the main loop at any time (they touch only the gain mailbox and an atomic
//   counter; nothing the interrupt waits on). configure() and the accessors only while the
//   interrupt does not tick this drive.
// Identification (DriveConfig::ident.test != none): on position ticks the test's schedule
//   (ident_sequence.h) gives i*_dse and i*_qse in place of the reference and the position
//   controller; the supervision, the hard limits and the current loops are the same.
// Commissioning (DriveConfig::ident.commission != none): the test's frame turns open loop (its speed
//   replaces p^ w_meas in the current loops) or the PWM is off (zero voltage, integrators at zero).
// The installation as the drive believes it (DriveParams): the current readings less the offset
//   compensation clarke(i_offset_a, i_offset_b, 0), then with phase_order acb the b/c swap (in the
//   stationary frame: the q component negated, for readings and the voltage command alike); the
//   measured angle and speed times encoder_direction (+1/-1).
// Frequency response (DriveConfig::excite.signal != off): on position ticks the excitation d
//   (excitation.h) is added to the position controller's i*_qse, before the watchdog's ramp and the
//   hard current limit; excitation_A() is the last d.
// No heap, no exceptions, no clock reads: the tick count is the drive's clock.
#include <atomic>
#include <cmath>
#include <cstdint>

#include "control/controller_params.h"
#include "control/drive_limits.h"
#include "control/drive_params.h"
#include "control/excitation.h"
#include "control/ident_sequence.h"
#include "control/position_controller.h"
#include "control/reference.h"
#include "control/scalar.h"
#include "control/transforms.h"
#include "control/vector_control.h"

namespace smc::control {

inline constexpr std::uint32_t kMaxMeasurementDelayTicks = 16;

struct DriveSensors {
  real_t i_ds_A, i_qs_A;   ///< measured stator currents, stationary frame
  real_t theta_rad;        ///< measured mechanical angle (used on position ticks)
  real_t omega_rad_per_s;  ///< measured mechanical speed (used on position ticks)
  real_t v_dc_V;           ///< DC-link voltage
};

struct DriveConfig {
  DriveParams drive{};  ///< with the controller's machine estimates resolved
  ControllerKind kind = ControllerKind::hosm;
  ControllerGains gains{};
  ReferenceParams reference{};
  const ReferenceTable* table = nullptr;      ///< kind table: nodes owned by the caller for the run
  real_t t_start_s = 0;                       ///< time of the first tick
  std::uint32_t measurement_delay_ticks = 0;  ///< 0..kMaxMeasurementDelayTicks position ticks
  bool prefluxed = true;                      ///< start with the d-axis integrator at Rs^ i*_dse
  std::uint32_t watchdog_ticks = 0;           ///< position ticks without a feed before the ramp; 0: off
  std::uint32_t ramp_ticks = 50;              ///< position ticks of the ramp 1 -> 0 (0: trip at once)
  DriveLimits limits{};                       ///< the target's hard limits (drive_limits.h)
  IdentParams ident{};    ///< an identification test in place of the position controller (ident_sequence.h)
  ExciteParams excite{};  ///< a frequency-response excitation added to i*_qse (excitation.h)
  /// Optional: the reference of position ticks 0 .. reference_sample_count - 1 evaluated beforehand
  /// (fill_reference_samples(), the same numbers): a caller that runs many drives on one reference
  /// shares them instead of evaluating it in each. Later ticks (or none given) are evaluated per tick.
  /// Owned by the caller for the run.
  const ReferenceSample* reference_samples = nullptr;
  std::uint32_t reference_sample_count = 0;
};

/// The current-loop period Tc and the position divider N_pos a drive with these parameters runs at.
inline real_t drive_period_s(const DriveParams& p) noexcept {
  return real_t(1) / p.f_current_Hz;
}
inline std::uint32_t drive_position_divider(const DriveParams& p) noexcept {
  const long n = std::lround(p.position_divider);
  return n < 1 ? 1u : static_cast<std::uint32_t>(n);
}
/// The time of position tick k: t_start + (k N_pos) Tc, exactly as a simulation computes its time.
inline real_t position_tick_time_s(real_t t_start_s, std::uint64_t k, std::uint32_t n_pos,
                                   real_t Tc_s) noexcept {
  return t_start_s + static_cast<real_t>(k * n_pos) * Tc_s;
}

/// out[k] = the reference a drive configured with `config` evaluates at position tick k, k < count
/// (for DriveConfig::reference_samples).
void fill_reference_samples(const DriveConfig& config, ReferenceSample* out, std::uint32_t count) noexcept;

/// One gain set from the main loop to the control tick: the drive's active gains and this slot are
/// the double buffer. The main loop owns the slot while it is empty, the tick while it is full.
class GainMailbox {
 public:
  /// false: the previous set has not been taken yet (try again later; nothing is overwritten).
  bool post(const ControllerGains& g) noexcept {
    if (full_.load(std::memory_order_acquire)) return false;
    slot_ = g;
    full_.store(true, std::memory_order_release);
    return true;
  }
  bool take(ControllerGains& g) noexcept {
    if (!full_.load(std::memory_order_acquire)) return false;
    g = slot_;
    full_.store(false, std::memory_order_release);
    return true;
  }
  void clear() noexcept { full_.store(false, std::memory_order_relaxed); }

 private:
  ControllerGains slot_{};
  std::atomic<bool> full_{false};
};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<std::uint32_t>::is_always_lock_free);

/// The drive's supervision at each position-tick boundary: the staged gains (GainMailbox) and the
/// heartbeat watchdog with its torque ramp. Without feed() for more than watchdog_ticks position
/// ticks the command scale steps down (n-1)/n, ..., 0 over ramp_ticks position ticks; the tick at
/// zero is the last (tripped). A late feed does not cancel a ramp: the link was gone too long.
/// post_gains() and feed() are the main loop's; everything else is the control tick's.
class DriveSupervisor {
 public:
  /// watchdog_ticks 0: no watchdog. ramp_ticks 0: trip on the first late tick, without a ramp.
  void configure(std::uint32_t watchdog_ticks, std::uint32_t ramp_ticks) noexcept {
    watchdog_ticks_ = watchdog_ticks;
    ramp_ticks_ = ramp_ticks;
    mailbox_.clear();
    feeds_seen_ = feeds_.load(std::memory_order_relaxed);
    ticks_since_feed_ = 0;
    ramping_ = false;
    tripped_ = false;
    ramp_done_ = 0;
    scale_ = real_t(1);
  }
  /// At a position-tick boundary: staged gains replace `gains`; returns the command scale.
  real_t on_position_tick(ControllerGains& gains) noexcept {
    ControllerGains staged;
    if (mailbox_.take(staged)) gains = staged;
    if (watchdog_ticks_ == 0) return scale_;
    const std::uint32_t feeds = feeds_.load(std::memory_order_relaxed);
    if (feeds != feeds_seen_) {
      feeds_seen_ = feeds;
      ticks_since_feed_ = 0;
    } else if (ticks_since_feed_ <= watchdog_ticks_) {
      ++ticks_since_feed_;
    }
    if (!ramping_ && ticks_since_feed_ > watchdog_ticks_) {
      ramping_ = true;
      ramp_done_ = 0;
    }
    if (!ramping_) return scale_;
    if (ramp_done_ < ramp_ticks_) ++ramp_done_;
    scale_ = ramp_ticks_ == 0
                 ? real_t(0)
                 : static_cast<real_t>(ramp_ticks_ - ramp_done_) / static_cast<real_t>(ramp_ticks_);
    if (ramp_done_ >= ramp_ticks_) tripped_ = true;
    return scale_;
  }
  bool post_gains(const ControllerGains& g) noexcept { return mailbox_.post(g); }
  void feed() noexcept { feeds_.fetch_add(1, std::memory_order_relaxed); }
  bool ramping() const noexcept { return ramping_; }
  bool tripped() const noexcept { return tripped_; }
  real_t scale() const noexcept { return scale_; }

 private:
  GainMailbox mailbox_;
  std::atomic<std::uint32_t> feeds_{0};
  std::uint32_t watchdog_ticks_ = 0;
  std::uint32_t ramp_ticks_ = 0;
  std::uint32_t feeds_seen_ = 0;
  std::uint32_t ticks_since_feed_ = 0;
  std::uint32_t ramp_done_ = 0;
  bool ramping_ = false;
  bool tripped_ = false;
  real_t scale_ = real_t(1);
};

class Drive {
 public:
  /// Resets every state for the next run (the configuration must be valid).
  void configure(const DriveConfig& config) noexcept;

  /// The next tick() is a position tick (it reads theta_rad and omega_rad_per_s).
  bool position_tick_due() const noexcept { return pos_phase_ == 0; }

  /// One current-loop tick (see the schedule above). kPlain: the caller has checked plain(), so the
  /// installation's corrections (identities then) are left out; the same numbers, fewer instructions.
  template <bool kPlain = false>
  void tick(const DriveSensors& in) noexcept;
  /// The installation is the ideal one (no offset compensation, phase order abc, encoder direction
  /// +1) and no commissioning or identification test runs: tick<true>() may be used (decided once
  /// in configure(), so the simulation's tick does not pay for the corrections it would not apply).
  bool plain() const noexcept { return plain_; }

  // --- The last tick's results (the telemetry).
  /// v*_dqs of the last tick (before the first: the prefluxing voltage; after a trip: zero). With a
  /// computation delay of one tick the inverter applies it over the next period, so the simulation
  /// advances its plant with command() before calling tick().
  DQ<real_t> command() const noexcept { return {vout_.v_ds_ref_V, vout_.v_qs_ref_V}; }
  const VectorControlOut& current_loop() const noexcept { return vout_; }
  const PositionControllerOut& position_out() const noexcept { return pc_out_; }
  const ReferenceSample& reference() const noexcept { return ref_; }
  real_t theta_meas_rad() const noexcept { return meas_.theta_rad; }  ///< as the controller used it
  real_t omega_meas_rad_per_s() const noexcept { return meas_.omega_rad_per_s; }
  real_t i_dse_ref_A() const noexcept { return i_dse_cmd_A_; }  ///< the drive's, or the test's
  /// An identification test (DriveConfig::ident) has run its course: the run should end.
  bool ident_done() const noexcept { return ident_done_; }
  /// The excitation added to i*_qse on the last position tick [A] (0 without one).
  real_t excitation_A() const noexcept { return excite_A_; }
  const ControllerGains& gains() const noexcept { return gains_; }
  ControllerKind kind() const noexcept { return cfg_.kind; }
  real_t command_scale() const noexcept { return supervisor_.scale(); }
  bool ramping() const noexcept { return supervisor_.ramping(); }
  /// The watchdog ramp reached zero torque, or a hard limit tripped: the run must end (trip()).
  bool tripped() const noexcept { return trip_ != DriveTrip::none || supervisor_.tripped(); }
  /// Why the drive tripped (a limit trip wins over a watchdog trip in the same tick).
  DriveTrip trip() const noexcept {
    return trip_ != DriveTrip::none ? trip_ : supervisor_.tripped() ? DriveTrip::watchdog : DriveTrip::none;
  }
  const DriveLimits& limits() const noexcept { return cfg_.limits; }
  /// The last tick's current command was cut by limits().i_max_A.
  bool current_clamped() const noexcept { return i_clamped_; }
  /// The last tick's voltage command was cut by limits().v_max_V.
  bool voltage_clamped() const noexcept { return v_clamped_; }
  /// Ticks since configure().
  std::uint64_t ticks() const noexcept {
    return pos_phase_ == 0 ? pos_ticks_ * n_pos_ : (pos_ticks_ - 1) * n_pos_ + pos_phase_;
  }
  real_t period_s() const noexcept { return Tc_s_; }
  std::uint32_t position_divider() const noexcept { return n_pos_; }

  /// Identification and replay: from the next position tick on, i*_qse is `i_qse_ref_A` in place of
  /// the position controller's or an identification test's (s = 0; the watchdog's ramp and the hard
  /// current limit still apply; a test keeps giving i*_dse).
  /// Called between ticks by the code that ticks the drive, before each position tick with its
  /// value; release_current_command() (or configure()) returns the command to the controller.
  void command_current(real_t i_qse_ref_A) noexcept {
    ext_i_qse_A_ = i_qse_ref_A;
    ext_current_ = true;
  }
  void release_current_command() noexcept { ext_current_ = false; }

  // --- Safe from the main loop while tick() runs in an interrupt.
  /// Gains for the next position tick on (validated by the caller). false: the previous post has
  /// not been taken yet; keep it staged and post again later.
  bool post_gains(const ControllerGains& g) noexcept { return supervisor_.post_gains(g); }
  /// A sign of life from the host (a HEARTBEAT).
  void feed_watchdog() noexcept { supervisor_.feed(); }

 private:
  struct Measured {
    real_t theta_rad;
    real_t omega_rad_per_s;
  };
  template <bool kPlain>
  void position_tick(const DriveSensors& in) noexcept;
  void check_position_limits(const DriveSensors& in) noexcept;
  void clamp_voltage() noexcept;
  /// An identification test's commands, within the hard current limit (i*_dse first).
  void ident_position_tick() noexcept;

  DriveConfig cfg_{};
  ControllerGains gains_{};
  CurrentLoopGains cl_{};
  real_t Tc_s_ = real_t(1e-4);
  real_t T_pos_s_ = real_t(2e-4);
  std::uint32_t n_pos_ = 2;
  std::uint32_t pos_phase_ = 0;
  std::uint64_t pos_ticks_ = 0;  ///< position ticks begun (the tick count is kept this way: cheaper)

  PositionControllerState pc_state_{};
  VectorControlState vc_state_{};
  PositionControllerOut pc_out_{};
  VectorControlOut vout_{};
  ReferenceSample ref_{};
  Measured meas_{};
  Measured meas_fifo_[kMaxMeasurementDelayTicks]{};
  std::uint32_t meas_pos_ = 0;

  DriveSupervisor supervisor_;  ///< the tick-boundary gain update and the watchdog
  // Hard limits, derived at configure() (squares: no square root per tick).
  DriveTrip trip_ = DriveTrip::none;
  real_t i_qse_max_A_ = 0;  ///< what i_max_A leaves for i*_qse next to i*_dse
  real_t i_trip_sq_ = 0;
  real_t v_max_sq_ = 0;
  bool limits_on_ = false;  ///< some hard limit is finite (with none, every check above is false: skipped)
  bool i_clamped_ = false;
  bool v_clamped_ = false;
  bool ext_current_ = false;  ///< command_current() replaces the position controller
  real_t ext_i_qse_A_ = 0;
  real_t i_dse_cmd_A_ = 0;  ///< i*_dse of this tick (an identification test changes it)
  bool ident_ = false;      ///< an identification test runs
  bool ident_done_ = false;
  IdentState ident_state_{};
  IdentSpeedLoop ident_loop_{};
  real_t vc_omega_rad_per_s_ = 0;     ///< the current loops' speed: measured, or a commissioning frame's
  bool pwm_off_ = false;              ///< commissioning offsets: zero voltage
  real_t off_d_A_ = 0, off_q_A_ = 0;  ///< offset compensation in the stationary frame
  real_t phase_sign_ = 1;             ///< -1: phase order acb (b and c swapped)
  real_t enc_sign_ = 1;               ///< encoder_direction
  bool plain_ = true;                 ///< see plain()
  bool excite_ = false;               ///< an excitation is configured
  ExciteState excite_state_{};
  real_t excite_A_ = 0;
};

// Inline: the simulation calls these 10 000 times per simulated second and inlines them into its tick.
template <bool kPlain>
inline void Drive::position_tick(const DriveSensors& in) noexcept {
  const real_t scale = supervisor_.on_position_tick(gains_);
  // Measurement delay: a short FIFO of position samples (a delay of 0 uses the sample at once).
  const Measured now = kPlain ? Measured{in.theta_rad, in.omega_rad_per_s}
                              : Measured{in.theta_rad * enc_sign_, in.omega_rad_per_s * enc_sign_};
  if (cfg_.measurement_delay_ticks == 0) {
    meas_ = now;
  } else {
    meas_ = meas_fifo_[meas_pos_];
    meas_fifo_[meas_pos_] = now;
    if (++meas_pos_ == cfg_.measurement_delay_ticks) meas_pos_ = 0;
  }
  // The tick's time only where it is used (with shared reference samples and no excitation: nowhere).
  const auto t = [this] { return position_tick_time_s(cfg_.t_start_s, pos_ticks_, n_pos_, Tc_s_); };
  ref_ = pos_ticks_ < cfg_.reference_sample_count ? cfg_.reference_samples[pos_ticks_]
                                                  : reference_at(cfg_.reference, cfg_.table, t());
  if constexpr (!kPlain) vc_omega_rad_per_s_ = meas_.omega_rad_per_s;  // plain: tick() reads meas_
  const PositionControllerIn pin{ref_.theta_rad, ref_.omega_rad_per_s, meas_.theta_rad,
                                 meas_.omega_rad_per_s};
  if (!kPlain && ident_) {
    ident_position_tick();
    // A replay of a test's recording: the schedule gives i*_dse (and the end), the recording the
    // i*_qse that the drive applied (the no_load speed loop acted on the measured, quantised speed).
    if (ext_current_) pc_out_.i_qse_ref_A = ext_i_qse_A_;
  } else {
    pc_out_ = ext_current_ ? PositionControllerOut{ext_i_qse_A_, real_t(0), false}
                           : position_controller_step(cfg_.kind, gains_, pc_state_, pin, T_pos_s_);
    if (excite_ && !ext_current_) {  // a replayed command holds its excitation already
      excite_A_ = excitation_at(cfg_.excite, excite_state_, t(), T_pos_s_);
      pc_out_.i_qse_ref_A += excite_A_;
    }
  }
  if (scale != real_t(1)) pc_out_.i_qse_ref_A *= scale;
  // The hard current limit, after every gain and tunable limit (a no-op when infinite).
  i_clamped_ = limits_on_ && (pc_out_.i_qse_ref_A > i_qse_max_A_ || pc_out_.i_qse_ref_A < -i_qse_max_A_);
  if (i_clamped_) {
    pc_out_.i_qse_ref_A = pc_out_.i_qse_ref_A > 0 ? i_qse_max_A_ : -i_qse_max_A_;
    pc_out_.saturated = true;
  }
}

inline void Drive::check_position_limits(const DriveSensors& in) noexcept {
  // The raw sensor readings (not the delayed ones the controller sees): the soonest trip. NaN does
  // not trip here (non_finite_state is the plant's / session's verdict).
  const real_t w = in.omega_rad_per_s < 0 ? -in.omega_rad_per_s : in.omega_rad_per_s;
  if (w > cfg_.limits.omega_max_rad_per_s)
    trip_ = DriveTrip::overspeed;
  else if (in.theta_rad > cfg_.limits.theta_max_rad || in.theta_rad < cfg_.limits.theta_min_rad)
    trip_ = DriveTrip::travel_limit;
  else if (pos_ticks_ >= cfg_.limits.max_run_ticks)
    trip_ = DriveTrip::run_length;
}

inline void Drive::clamp_voltage() noexcept {
  const real_t v_sq = vout_.v_ds_ref_V * vout_.v_ds_ref_V + vout_.v_qs_ref_V * vout_.v_qs_ref_V;
  v_clamped_ = v_sq > v_max_sq_;
  if (v_clamped_) {
    const real_t k = cfg_.limits.v_max_V / std::sqrt(v_sq);
    vout_.v_ds_ref_V *= k;
    vout_.v_qs_ref_V *= k;
  }
}

template <bool kPlain>
inline void Drive::tick(const DriveSensors& in) noexcept {
  if (limits_on_) {
    if (trip_ == DriveTrip::none &&
        in.i_ds_A * in.i_ds_A + in.i_qs_A * in.i_qs_A > i_trip_sq_)  // every tick: the fastest trip
      trip_ = DriveTrip::overcurrent;
    if (pos_phase_ == 0 && trip_ == DriveTrip::none) check_position_limits(in);
  }
  if (trip_ != DriveTrip::none) {  // a hard-limit trip: no voltage from this tick on, until configure()
    vout_.v_ds_ref_V = vout_.v_qs_ref_V = real_t(0);
    pc_out_.i_qse_ref_A = real_t(0);
    if (pos_phase_ == 0) ++pos_ticks_;
    if (++pos_phase_ == n_pos_) pos_phase_ = 0;
    return;
  }
  if (pos_phase_ == 0) {
    if (supervisor_.tripped()) {  // after the ramp: no torque, no voltage, until configure()
      vout_.v_ds_ref_V = vout_.v_qs_ref_V = real_t(0);
      ++pos_ticks_;
      if (++pos_phase_ == n_pos_) pos_phase_ = 0;
      return;
    }
    position_tick<kPlain>(in);
    ++pos_ticks_;
  }
  if constexpr (kPlain) {  // the corrections below with their identities: x - 0, x * 1, no PWM off
    const VectorControlIn vin{in.i_ds_A,    in.i_qs_A,           meas_.omega_rad_per_s,
                              i_dse_cmd_A_, pc_out_.i_qse_ref_A, in.v_dc_V};
    vector_control_step(cl_, vc_state_, vin, Tc_s_, vout_);
    if (limits_on_) clamp_voltage();
    if (++pos_phase_ == n_pos_) pos_phase_ = 0;
    return;
  }
  const VectorControlIn vin{in.i_ds_A - off_d_A_, (in.i_qs_A - off_q_A_) * phase_sign_,
                            vc_omega_rad_per_s_,  i_dse_cmd_A_,
                            pc_out_.i_qse_ref_A,  in.v_dc_V};
  vector_control_step(cl_, vc_state_, vin, Tc_s_, vout_);
  vout_.v_qs_ref_V *= phase_sign_;
  if (pwm_off_) [[unlikely]] {
    vout_.v_ds_ref_V = vout_.v_qs_ref_V = vout_.v_dse_V = vout_.v_qse_V = real_t(0);
    vc_state_.int_d_V = vc_state_.int_q_V = real_t(0);
  }
  if (limits_on_) clamp_voltage();
  if (++pos_phase_ == n_pos_) pos_phase_ = 0;
}

}  // namespace smc::control
