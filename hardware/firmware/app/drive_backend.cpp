#include "hardware/firmware/app/drive_backend.h"

#include <cmath>

#include "hardware/firmware/board.h"
#include "hardware/target/drive_fault.h"
#include "hardware/target/pil_step.h"

namespace smc::fw {

namespace {

bool finite_state(const model::PlantState<float>& x) noexcept {
  const float v[] = {x.i.i_ds_A, x.i.i_qs_A, x.i.i_dr_A,          x.i.i_qr_A,
                     x.i.i_dm_A, x.i.i_qm_A, x.omega_r_rad_per_s, x.theta_r_rad};
  for (float f : v)
    if (!std::isfinite(f) || std::fabs(f) > 1e6f) return false;
  return true;
}

}  // namespace

DriveBackend::DriveBackend(std::uint32_t f_current_Hz, std::uint32_t position_divider) noexcept
    : header_(telemetry_header()), f_current_Hz_(f_current_Hz), position_divider_(position_divider) {
  protocol::find_param("f_current_Hz", f_current_id_);
  protocol::find_param("position_divider", divider_id_);
}

bool DriveBackend::setup(const model::LoadParams& load, double duration_s) noexcept {
  load_ = load;
  duration_s_ = duration_s;
  model::EmbeddedPlantOptions opt;
  opt.h_s = 1.0 / f_current_Hz_;
  // The DC-motor load condition starts ramping in before t = 0 (model::start_time_s).
  t_start_s_ =
      load.condition == 2.0 && load.ramp_start_s < 0.0 ? static_cast<float>(load.ramp_start_s) : 0.0f;
  Tc_s_ = static_cast<float>(opt.h_s);
  return plant_.configure(model::PlantParams{}, load, opt) == model::EmbeddedConfigure::ok;
}

protocol::ParamStatus DriveBackend::check_write(protocol::ParamId id, double value) const noexcept {
  // The loop rates define the tick rate the HELLO announced: only the value in force may be written.
  if (id == f_current_id_ && value != f_current_Hz_) return protocol::ParamStatus::read_only;
  if (id == divider_id_ && value != position_divider_) return protocol::ParamStatus::read_only;
  return protocol::ParamStatus::ok;
}

protocol::CommandResult DriveBackend::begin_run(const protocol::ParamSet& params,
                                                control::ControllerKind kind,
                                                const target::RunSetup& setup) noexcept {
  // The interrupt does not touch the run state now (run_active_ is false between runs).
  if (run_active_.load(std::memory_order_acquire)) return protocol::CommandResult::busy;
  if (!plant_.configured() && setup.mode == protocol::RunMode::own_plant)
    return protocol::CommandResult::invalid_value;
  // A reference table lives on the host (it is not in the parameter set): not on this target.
  if (control::reference_kind(params.reference) == control::ReferenceKind::table)
    return protocol::CommandResult::invalid_value;
  control::DriveConfig dc;
  dc.drive = params.drive;
  dc.kind = kind;
  dc.gains = params.gains;
  dc.reference = params.reference;
  dc.excite = params.excite;
  dc.t_start_s = setup.mode == protocol::RunMode::pil ? 0.0f : t_start_s_;
  dc.measurement_delay_ticks = 0;
  dc.ident = params.ident;
  dc.prefluxed = control::ident_run_starts_fluxed(params.ident);
  dc.watchdog_ticks = setup.watchdog_ticks;
  dc.ramp_ticks = setup.ramp_ticks;
  dc.limits.i_max_A = kLimitCurrentA;
  dc.limits.i_trip_A = kLimitCurrentTripA;
  dc.limits.v_max_V = kLimitVoltageV;
  dc.limits.omega_max_rad_per_s = kLimitSpeedRadPerS;
  dc.limits.theta_min_rad = -kLimitTravelRad;
  dc.limits.theta_max_rad = kLimitTravelRad;
  dc.limits.max_run_ticks = static_cast<std::uint64_t>(kLimitRunS * f_current_Hz_ /
                                                       (position_divider_ >= 1.0 ? position_divider_ : 1.0));
  drive_.configure(dc);
  mode_ = setup.mode;
  if (mode_ == protocol::RunMode::own_plant) {
    // At rest, with the rotor flux built up along theta_e = 0 at the drive's i*_dse (as the
    // simulation starts), or without flux for a standstill identification test.
    plant_.reset();
    model::PlantState<float> x{};
    if (dc.prefluxed) {
      x.i.i_ds_A = params.drive.i_dse_ref_A;
      model::settle_magnetising(x);
    }
    plant_.set_state(x);
  }
  // An identification test runs for its own length (it ends by itself), a normal run for the
  // configured duration.
  const double ticks = control::ident_active(params.ident)
                           ? static_cast<double>(control::ident_duration_s(params.ident)) * f_current_Hz_
                           : (duration_s_ - static_cast<double>(dc.t_start_s)) * f_current_Hz_;
  ticks_total_ = ticks > 0.0 ? static_cast<std::uint32_t>(std::lround(ticks)) : 0u;
  tick_ = 0;
  done_ = false;
  pending_ = Record{};
  samples_.reset();
  pil_in_.reset();
  pil_out_.reset();
  run_active_.store(true, std::memory_order_release);  // the interrupt owns the run state from here
  return protocol::CommandResult::ok;
}

bool DriveBackend::tick(std::span<float> values, protocol::FaultCode& fault) noexcept {
  Record r;
  fault = protocol::FaultCode::none;
  if (!samples_.pop(r)) {  // not reached: the main loop ticks the session only when a sample waits
    fault = protocol::FaultCode::internal;
    return false;
  }
  for (std::size_t c = 0; c < values.size() && c < kTelemetryChannelCount; ++c) values[c] = r.values[c];
  fault = r.fault;
  return !r.last;
}

bool DriveBackend::pil_poll(protocol::PilCommand& command, protocol::FaultCode& fault) noexcept {
  if (!pil_out_.pop(command)) return false;
  // The trip cause is latched by the interrupt before it queued this command.
  fault = (command.flags & protocol::kPilTripped) != 0 ? target::fault_of(drive_.trip())
                                                       : protocol::FaultCode::none;
  return true;
}

void DriveBackend::stats(protocol::TargetStats& s) const noexcept {
  s.clock_Hz = board::core_Hz();
  s.control_Hz = static_cast<std::uint32_t>(f_current_Hz_);
  s.control_ticks = board::control_ticks();
  s.overruns = overruns_.load(std::memory_order_relaxed);
  s.cycles_last = cost_last_.load(std::memory_order_relaxed);
  s.cycles_max = cost_max_.load(std::memory_order_relaxed);
  s.cycles_mean = cost_mean_.load(std::memory_order_relaxed);
  s.jitter_max_cycles = jitter_max_.load(std::memory_order_relaxed);
  s.stack_used_bytes = static_cast<std::uint32_t>(board::stack_high_water_bytes());
  s.stack_size_bytes = static_cast<std::uint32_t>(board::stack_size_bytes());
}

// ---- The control interrupt.

void DriveBackend::control_tick() noexcept {
  const std::uint32_t entry = board::cycles();
  if (period_cycles_ == 0) period_cycles_ = board::core_Hz() / static_cast<std::uint32_t>(f_current_Hz_);
  bool worked = false;
  if (run_active_.load(std::memory_order_acquire) && !done_)
    worked = mode_ == protocol::RunMode::own_plant ? (plant_tick(), true) : pil_tick();
  profile(entry, board::cycles() - entry, worked);
}

void DriveBackend::capture(Record& r) const noexcept {
  const auto& ref = drive_.reference();
  const auto& pc = drive_.position_out();
  const auto& vc = drive_.current_loop();
  const float theta = drive_.theta_meas_rad(), omega = drive_.omega_meas_rad_per_s();
  const float v[kTelemetryChannelCount] = {ref.theta_rad,
                                           theta,
                                           ref.omega_rad_per_s,
                                           omega,
                                           theta - ref.theta_rad,
                                           omega - ref.omega_rad_per_s,
                                           pc.i_qse_ref_A,
                                           vc.i_qse_A,
                                           vc.i_dse_A,
                                           pc.s_rad_per_s,
                                           vc.v_dse_V,
                                           vc.v_qse_V};
  for (std::size_t c = 0; c < kTelemetryChannelCount; ++c) r.values[c] = v[c];
}

void DriveBackend::plant_tick() noexcept {
  // The order of model::ClosedLoop::tick: the sensors read the state at t, the inverter applies the
  // previous tick's command over [t, t + Tc] (the one-tick computation delay), the drive computes.
  const bool position_tick = drive_.position_tick_due();
  const control::DriveSensors in{plant_.i_ds_A(), plant_.i_qs_A(), plant_.theta_r_rad(),
                                 plant_.omega_r_rad_per_s(), plant_.V_dc_V()};
  const float t = t_start_s_ + static_cast<float>(tick_) * Tc_s_;
  const auto v = drive_.command();
  plant_.step(v.d, v.q, t + 0.5f * Tc_s_);
  drive_.tick(in);
  ++tick_;
  if (position_tick) capture(pending_);
  if (!drive_.position_tick_due()) return;  // the position period goes on
  // The end of a position period: its sample goes out, marked when it is the run's last.
  pending_.last = true;
  if (!finite_state(plant_.state()))
    pending_.fault = protocol::FaultCode::non_finite_state;
  else if (drive_.tripped())
    pending_.fault = target::fault_of(drive_.trip());
  else if (tick_ >= ticks_total_)
    pending_.fault = protocol::FaultCode::none;
  else
    pending_.last = false;
  if (!samples_.push(pending_)) ++samples_lost_;
  if (pending_.last) done_ = true;
  pending_.last = false;
}

bool DriveBackend::pil_tick() noexcept {
  protocol::PilSensors in;
  if (!pil_in_.pop(in)) return false;
  const protocol::PilCommand c = target::pil_step(drive_, in);
  pil_out_.push(c);  // room for it: the host sends the next step only after this answer
  if (drive_.tripped()) done_ = true;
  return true;
}

void DriveBackend::profile(std::uint32_t entry, std::uint32_t cost, bool worked) noexcept {
  // The cost figures describe the drive's ticks (an idle interrupt, or a PIL tick without readings,
  // would only dilute them); overruns and jitter concern every interrupt.
  if (worked) {
    cost_last_.store(cost, std::memory_order_relaxed);
    if (cost > cost_max_.load(std::memory_order_relaxed)) cost_max_.store(cost, std::memory_order_relaxed);
    // A running mean over about 1024 ticks (the plain mean while fewer have run).
    ++cost_count_;
    cost_mean_f_ += (static_cast<float>(cost) - cost_mean_f_) /
                    static_cast<float>(cost_count_ < 1024 ? cost_count_ : 1024u);
    cost_mean_.store(static_cast<std::uint32_t>(cost_mean_f_ + 0.5f), std::memory_order_relaxed);
  }
  if (cost > period_cycles_) overruns_.fetch_add(1, std::memory_order_relaxed);
  if (have_entry_) {
    const std::uint32_t gap = entry - prev_entry_;
    const std::uint32_t late = gap > period_cycles_ ? gap - period_cycles_ : period_cycles_ - gap;
    if (late > jitter_max_.load(std::memory_order_relaxed))
      jitter_max_.store(late, std::memory_order_relaxed);
  }
  prev_entry_ = entry;
  have_entry_ = true;
}

}  // namespace smc::fw
