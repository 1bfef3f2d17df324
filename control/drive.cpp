#include "control/drive.h"

#include <cmath>

namespace smc::control {

void Drive::configure(const DriveConfig& config) noexcept {
  cfg_ = config;
  if (cfg_.measurement_delay_ticks > kMaxMeasurementDelayTicks)
    cfg_.measurement_delay_ticks = kMaxMeasurementDelayTicks;
  gains_ = cfg_.gains;
  cl_ = derive_current_loop(cfg_.drive);
  Tc_s_ = real_t(1) / cfg_.drive.f_current_Hz;
  const long n = std::lround(cfg_.drive.position_divider);
  n_pos_ = n < 1 ? 1u : static_cast<std::uint32_t>(n);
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
}

}  // namespace smc::control
