#include "control/drive.h"

#include <cmath>

namespace smc::control {

void Drive::configure(const DriveConfig& config) noexcept {
  cfg_ = config;
  // Hard limits: i*_dse first (the flux), i*_qse gets what is left of i_max_A (below). Infinite
  // limits leave every value as it is (inf * inf = inf; sqrt(inf) = inf).
  const DriveLimits& l = cfg_.limits;
  if (cfg_.drive.i_dse_ref_A > l.i_max_A) cfg_.drive.i_dse_ref_A = l.i_max_A;
  if (cfg_.drive.i_dse_ref_A < -l.i_max_A) cfg_.drive.i_dse_ref_A = -l.i_max_A;
  if (cfg_.measurement_delay_ticks > kMaxMeasurementDelayTicks)
    cfg_.measurement_delay_ticks = kMaxMeasurementDelayTicks;
  gains_ = cfg_.gains;
  cl_ = derive_current_loop(cfg_.drive);
  Tc_s_ = drive_period_s(cfg_.drive);
  n_pos_ = drive_position_divider(cfg_.drive);
  T_pos_s_ = Tc_s_ * static_cast<real_t>(n_pos_);
  pos_phase_ = 0;
  pos_ticks_ = 0;

  reset(pc_state_);
  vc_state_ = VectorControlState{};
  pc_out_ = PositionControllerOut{};
  vout_ = VectorControlOut{};
  ref_ = ReferenceSample{};
  // The delayed measurements start as the shaft at rest at the origin (where every run starts).
  meas_ = Measured{};
  for (auto& m : meas_fifo_) m = Measured{};
  meas_pos_ = 0;
  if (cfg_.prefluxed) {
    // At rest with the rotor flux built up along theta_e = 0: the d-axis integrator holds the
    // resistive drop, which is also the voltage applied before the first tick (command()).
    vc_state_.int_d_V = cfg_.drive.est_R_s_Ohm * cfg_.drive.i_dse_ref_A;
    vout_.v_ds_ref_V = vc_state_.int_d_V;
  }

  supervisor_.configure(cfg_.watchdog_ticks, cfg_.ramp_ticks);

  const real_t rest_sq = l.i_max_A * l.i_max_A - cfg_.drive.i_dse_ref_A * cfg_.drive.i_dse_ref_A;
  i_qse_max_A_ = rest_sq > real_t(0) ? std::sqrt(rest_sq) : real_t(0);
  i_trip_sq_ = l.i_trip_A * l.i_trip_A;
  v_max_sq_ = l.v_max_V * l.v_max_V;
  constexpr DriveLimits kNone{};
  limits_on_ = l.i_max_A != kNone.i_max_A || l.i_trip_A != kNone.i_trip_A || l.v_max_V != kNone.v_max_V ||
               l.omega_max_rad_per_s != kNone.omega_max_rad_per_s || l.theta_min_rad != kNone.theta_min_rad ||
               l.theta_max_rad != kNone.theta_max_rad || l.max_run_ticks != kNone.max_run_ticks;
  trip_ = DriveTrip::none;
  i_clamped_ = v_clamped_ = false;
  ext_current_ = false;
  i_dse_cmd_A_ = cfg_.drive.i_dse_ref_A;
  ident_ = ident_active(cfg_.ident);
  vc_omega_rad_per_s_ = real_t(0);
  pwm_off_ = false;
  // clarke(i_offset_a, i_offset_b, 0): the readings' offsets in the stationary frame.
  off_d_A_ = real_t(2) / real_t(3) * (cfg_.drive.i_offset_a_A - real_t(0.5) * cfg_.drive.i_offset_b_A);
  off_q_A_ = cfg_.drive.i_offset_b_A / std::sqrt(real_t(3));
  phase_sign_ =
      param_enum(cfg_.drive.phase_order, PhaseOrder::abc) == PhaseOrder::acb ? real_t(-1) : real_t(1);
  enc_sign_ = cfg_.drive.encoder_direction < real_t(0) ? real_t(-1) : real_t(1);
  // x - (+0) and x * 1 are x exactly (x - (-0) is not for x = -0: a -0 offset is not plain).
  plain_ = !ident_ && off_d_A_ == real_t(0) && !std::signbit(off_d_A_) && off_q_A_ == real_t(0) &&
           !std::signbit(off_q_A_) && phase_sign_ == real_t(1) && enc_sign_ == real_t(1);
  ident_done_ = false;
  ident_state_ = IdentState{};
  excite_ = excite_signal(cfg_.excite) != ExciteSignal::off;
  excite_state_ = ExciteState{};
  excite_A_ = real_t(0);
  ident_loop_ = IdentSpeedLoop{cfg_.gains.ppi_KPS_A_s_per_rad, cfg_.gains.ppi_KIS_A_per_rad};
}

void Drive::ident_position_tick() noexcept {
  const real_t t = static_cast<real_t>(pos_ticks_ * n_pos_) * Tc_s_;
  const IdentCommand c = ident_step(cfg_.ident, ident_state_, t, meas_.omega_rad_per_s, T_pos_s_,
                                    cfg_.drive.i_dse_ref_A, ident_loop_);
  ident_done_ = c.done;
  const real_t i_max = cfg_.limits.i_max_A;
  i_dse_cmd_A_ = c.i_dse_A > i_max ? i_max : c.i_dse_A < -i_max ? -i_max : c.i_dse_A;
  const real_t rest_sq = i_max * i_max - i_dse_cmd_A_ * i_dse_cmd_A_;
  i_qse_max_A_ = rest_sq > real_t(0) ? std::sqrt(rest_sq) : real_t(0);
  pc_out_ = PositionControllerOut{c.i_qse_A, real_t(0), false};
  pwm_off_ = c.pwm_off;
  // An open-loop frame: the current loops turn at the test's speed (as if p^ w were it; i*_qse = 0,
  // so no slip is added).
  if (c.open_loop) vc_omega_rad_per_s_ = c.frame_omega_e_rad_per_s / cl_.pole_pairs;
}

void fill_reference_samples(const DriveConfig& config, ReferenceSample* out, std::uint32_t count) noexcept {
  const real_t Tc_s = drive_period_s(config.drive);
  const std::uint32_t n_pos = drive_position_divider(config.drive);
  for (std::uint32_t k = 0; k < count; ++k)
    out[k] =
        reference_at(config.reference, config.table, position_tick_time_s(config.t_start_s, k, n_pos, Tc_s));
}

const char* check_limits(const DriveLimits& l) noexcept {
  // Written so that NaN fails every test (a comparison with NaN is false).
  if (!(l.i_max_A > real_t(0))) return "i_max_A must be > 0";
  if (!(l.i_trip_A >= l.i_max_A)) return "i_trip_A must be >= i_max_A";
  if (!(l.v_max_V > real_t(0))) return "v_max_V must be > 0";
  if (!(l.omega_max_rad_per_s > real_t(0))) return "omega_max_rad_per_s must be > 0";
  if (!(l.theta_min_rad < l.theta_max_rad)) return "theta_min_rad must be < theta_max_rad";
  if (l.max_run_ticks == 0) return "max_run_ticks must be >= 1";
  return "";
}

}  // namespace smc::control
