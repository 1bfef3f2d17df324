#pragma once
// Indirect field orientation with synchronous-frame PI current regulators (spec section 6), one call
// per current-loop tick. Inputs: measured stator currents (stationary frame), measured mechanical
// speed, the current commands i*_dse, i*_qse, the DC-link voltage. Output: the stationary-frame
// voltage reference for the inverter.
//
//   slip:        w_sl = (Rr^/Lr^) i*_qse / i*_dse,   w_e = p w_r + w_sl,   theta_e += w_e dt
//   park:        i_dqe = P(theta_e) i_dqs
//   PI:          v_dqe = Kp (i*_dqe - i_dqe) + Ki * integral(i*_dqe - i_dqe)
//   decoupling:  v_de -= w_e sigma Ls i_qe,   v_qe += w_e (sigma Ls i_de + (Lm^2/Lr) i*_de)
//   limit:       |v_dqe| <= V_dc/sqrt(3), integration held while limited (anti-windup)
//   delay comp.: v_dqs = P^-1(theta_e + 1.5 w_e dt) v_dqe - the voltage is applied one period later
//                and the frame turns meanwhile; 1.5 periods is the mid-point of its application.
#include "control/drive_params.h"
#include "control/scalar.h"

namespace smc::control {

struct CurrentLoopGains {
  real_t Kp_V_per_A;
  real_t Ki_V_per_A_s;
  real_t sigma_Ls_H;
  real_t Lm2_over_Lr_H;
  real_t slip_gain_per_s;  ///< Rr^/Lr^
  real_t pole_pairs;
};

/// Gains tuned for the bandwidth from the controller's machine estimates.
CurrentLoopGains derive_current_loop(const DriveParams& p) noexcept;

inline constexpr int kResyncTicks = 64;  ///< cos/sin of theta_e recomputed from the angle this often

struct VectorControlState {
  real_t theta_e_rad = 0;  ///< rotor-flux angle at the next sampling instant
  real_t int_d_V = 0;
  real_t int_q_V = 0;
  real_t cos_theta_e = 1;  ///< carried with theta_e (see kResyncTicks)
  real_t sin_theta_e = 0;
  int ticks_since_resync = 0;  ///< 0: recompute cos/sin from theta_e on the next tick
};

struct VectorControlIn {
  real_t i_ds_A, i_qs_A;     ///< measured, stationary frame
  real_t omega_r_rad_per_s;  ///< measured mechanical speed
  real_t i_dse_ref_A, i_qse_ref_A;
  real_t v_dc_V;
};

struct VectorControlOut {
  real_t v_ds_ref_V, v_qs_ref_V;  ///< stationary-frame voltage command
  real_t i_dse_A, i_qse_A;        ///< measured currents in the synchronous frame
  real_t v_dse_V, v_qse_V;        ///< synchronous-frame voltage command (after the limit)
  real_t theta_e_rad;             ///< angle used for the Park transform of this tick
  real_t omega_e_rad_per_s;
  bool voltage_limited;
};

/// One tick, written into `out` (a caller that keeps the result in its own state avoids a copy).
void vector_control_step(const CurrentLoopGains& g, const DriveParams& p, VectorControlState& s,
                         const VectorControlIn& in, real_t dt_s, VectorControlOut& out) noexcept;

inline VectorControlOut vector_control_step(const CurrentLoopGains& g, const DriveParams& p, VectorControlState& s,
                                            const VectorControlIn& in, real_t dt_s) noexcept {
  VectorControlOut out;
  vector_control_step(g, p, s, in, dt_s, out);
  return out;
}

}  // namespace smc::control
