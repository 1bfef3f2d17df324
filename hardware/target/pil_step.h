#pragma once
// One processor-in-the-loop step of a drive (docs/protocol.md, "Processor-in-the-loop"): the
// readings of PIL_SENSORS into one control::Drive::tick, its result as the PIL_COMMAND answer. The
// one definition of that mapping, for every target (smc-target's double drive, the firmware's float
// one). Target code: no heap, no exceptions.
#include "control/drive.h"
#include "hardware/protocol/messages.h"

namespace smc::target {

inline protocol::PilCommand pil_step(control::Drive& drive, const protocol::PilSensors& in) noexcept {
  using control::real_t;
  const bool position_tick = drive.position_tick_due();
  drive.tick(control::DriveSensors{static_cast<real_t>(in.i_ds_A), static_cast<real_t>(in.i_qs_A),
                                   static_cast<real_t>(in.theta_rad), static_cast<real_t>(in.omega_rad_per_s),
                                   static_cast<real_t>(in.v_dc_V)});
  const auto v = drive.command();
  const auto& pc = drive.position_out();
  const auto& vc = drive.current_loop();
  protocol::PilCommand c;
  c.step = in.step;
  c.v_ds_V = static_cast<float>(v.d);
  c.v_qs_V = static_cast<float>(v.q);
  c.i_qse_ref_A = static_cast<float>(pc.i_qse_ref_A);
  c.s_rad_per_s = static_cast<float>(pc.s_rad_per_s);
  c.i_qse_A = static_cast<float>(vc.i_qse_A);
  c.i_dse_A = static_cast<float>(vc.i_dse_A);
  c.v_dse_V = static_cast<float>(vc.v_dse_V);
  c.v_qse_V = static_cast<float>(vc.v_qse_V);
  c.flags = static_cast<std::uint8_t>(
      (pc.saturated ? protocol::kPilCurrentLimited : 0) |
      (vc.voltage_limited || drive.voltage_clamped() ? protocol::kPilVoltageLimited : 0) |
      (position_tick ? protocol::kPilPositionTick : 0) | (drive.tripped() ? protocol::kPilTripped : 0));
  return c;
}

}  // namespace smc::target
