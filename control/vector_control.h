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
#include <cmath>

#include "control/drive_params.h"
#include "control/scalar.h"
#include "control/transforms.h"

namespace smc::control {

struct CurrentLoopGains {
  real_t Kp_V_per_A;
  real_t Ki_V_per_A_s;
  real_t sigma_Ls_H;
  real_t Lm2_over_Lr_H;
  real_t slip_gain_per_s;  ///< Rr^/Lr^
  real_t pole_pairs;
  bool decoupling;          ///< DriveParams::decoupling != 0 (decoded once, not per tick)
  bool delay_compensation;  ///< DriveParams::delay_compensation != 0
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
  // slip_gain / i*_dse for the pair below, formed when either changes: the division then stays off the
  // tick's path from i*_qse to the voltage (on the simulation's critical dependency chain).
  real_t slip_i_dse_A = 0;
  real_t slip_gain_per_s = 0;
  real_t slip_per_A_s = 0;
  // The rotations of the last tick, by d_th (cd, sd) and by the delay compensation (ca, sa), for the
  // w_e, dt and delay_compensation below: between position ticks w_e is unchanged, so they are reused.
  real_t rot_omega_e_rad_per_s = 0;
  real_t rot_dt_s = 0;
  bool rot_delay_compensation = false;
  bool rot_valid = false;
  real_t rot_cd = 1, rot_sd = 0, rot_ca = 1, rot_sa = 0;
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

namespace vector_control_detail {
inline constexpr real_t kTwoPi = real_t(6.283185307179586);
inline constexpr real_t kPi = real_t(3.141592653589793);
// cos and sin of a small angle by their Taylor series to a^6 and a^7 (Horner form) for |a| < 0.05
// rad, else libm. The first omitted terms, a^8/8! and a^9/9!, are below 1e-15 and 6e-18 there, and
// below rounding for |a| < 0.025 (the half step of |w_e| < 500 rad/s at 10 kHz).
inline void cos_sin(real_t a, real_t& ca, real_t& sa) noexcept {
  if (std::abs(a) < real_t(0.05)) {
    constexpr real_t c2 = real_t(-1) / 2, c4 = real_t(1) / 24, c6 = real_t(-1) / 720;
    constexpr real_t s3 = real_t(-1) / 6, s5 = real_t(1) / 120, s7 = real_t(-1) / 5040;
    const real_t a2 = a * a;
    ca = real_t(1) + a2 * (c2 + a2 * (c4 + a2 * c6));
    sa = a + a * a2 * (s3 + a2 * (s5 + a2 * s7));
  } else {
    ca = std::cos(a);
    sa = std::sin(a);
  }
}
}  // namespace vector_control_detail

/// One tick, written into `out` (a caller that keeps the result in its own state avoids a copy).
/// Inline: the simulation calls it 10 000 times per simulated second and inlines it into its tick.
inline void vector_control_step(const CurrentLoopGains& g, VectorControlState& s, const VectorControlIn& in,
                                real_t dt_s, VectorControlOut& out) noexcept {
  using namespace vector_control_detail;
  // Every field of out is set below; in is read before the first write (they never alias anyway).
  const real_t i_d_ref = in.i_dse_ref_A;
  if (i_d_ref != s.slip_i_dse_A || g.slip_gain_per_s != s.slip_gain_per_s) [[unlikely]] {
    s.slip_i_dse_A = i_d_ref;
    s.slip_gain_per_s = g.slip_gain_per_s;
    s.slip_per_A_s = i_d_ref > real_t(0) ? g.slip_gain_per_s / i_d_ref : real_t(0);
  }
  const real_t omega_sl = i_d_ref > real_t(0) ? s.slip_per_A_s * in.i_qse_ref_A : real_t(0);
  const real_t omega_e = g.pole_pairs * in.omega_r_rad_per_s + omega_sl;

  // cos/sin of theta_e are carried in the state and turned by each tick's increment; they are
  // recomputed from the angle every kResyncTicks ticks (and after a reset) so rounding cannot drift.
  if (s.ticks_since_resync == 0) {
    s.cos_theta_e = std::cos(s.theta_e_rad);
    s.sin_theta_e = std::sin(s.theta_e_rad);
  }
  const real_t c = s.cos_theta_e;
  const real_t sn = s.sin_theta_e;
  const DQ<real_t> ie = park(DQ<real_t>{in.i_ds_A, in.i_qs_A}, c, sn);

  const real_t e_d = i_d_ref - ie.d;
  const real_t e_q = in.i_qse_ref_A - ie.q;
  const real_t int_d = s.int_d_V + g.Ki_V_per_A_s * e_d * dt_s;
  const real_t int_q = s.int_q_V + g.Ki_V_per_A_s * e_q * dt_s;
  real_t v_d = g.Kp_V_per_A * e_d + int_d;
  real_t v_q = g.Kp_V_per_A * e_q + int_q;
  if (g.decoupling) {
    v_d -= omega_e * g.sigma_Ls_H * ie.q;
    v_q += omega_e * (g.sigma_Ls_H * ie.d + g.Lm2_over_Lr_H * i_d_ref);
  }
  const real_t v_max2 = in.v_dc_V * in.v_dc_V / real_t(3);
  const real_t v_mag2 = v_d * v_d + v_q * v_q;
  out.voltage_limited = v_mag2 > v_max2;
  if (out.voltage_limited) {
    const real_t k = std::sqrt(v_max2 / v_mag2);
    v_d *= k;
    v_q *= k;
  } else {
    s.int_d_V = int_d;  // integrate only while the voltage is not limited (anti-windup)
    s.int_q_V = int_q;
  }

  // The frame turns by d_th = w_e dt this tick; the output angle is theta_e + a, a = 1.5 d_th (delay
  // compensation). Both rotations come from cos/sin of d_th/2 by one series (|d_th/2| < 0.05 rad:
  // |w_e| < 1000 rad/s at 10 kHz): d_th = 2 (d_th/2), a = d_th + d_th/2.
  const real_t d_th = omega_e * dt_s;
  if (!s.rot_valid || omega_e != s.rot_omega_e_rad_per_s || dt_s != s.rot_dt_s ||
      g.delay_compensation != s.rot_delay_compensation) {
    real_t cd, sd, ca, sa;
    cos_sin(real_t(0.5) * d_th, ca, sa);  // ca, sa: of d_th/2 for now
    if (std::abs(d_th) < real_t(0.1)) {
      cd = real_t(1) - real_t(2) * sa * sa;
      sd = real_t(2) * sa * ca;
    } else {
      cos_sin(d_th, cd, sd);
    }
    if (g.delay_compensation) {
      const real_t ch = ca, sh = sa;
      ca = cd * ch - sd * sh;
      sa = sd * ch + cd * sh;
    } else {
      ca = real_t(1);
      sa = real_t(0);
    }
    s.rot_omega_e_rad_per_s = omega_e;
    s.rot_dt_s = dt_s;
    s.rot_delay_compensation = g.delay_compensation;
    s.rot_valid = true;
    s.rot_cd = cd;
    s.rot_sd = sd;
    s.rot_ca = ca;
    s.rot_sa = sa;
  }
  const real_t cd = s.rot_cd, sd = s.rot_sd, ca = s.rot_ca, sa = s.rot_sa;
  const DQ<real_t> vs = inverse_park(DQ<real_t>{v_d, v_q}, c * ca - sn * sa, sn * ca + c * sa);

  out.v_ds_ref_V = vs.d;
  out.v_qs_ref_V = vs.q;
  out.i_dse_A = ie.d;
  out.i_qse_A = ie.q;
  out.v_dse_V = v_d;
  out.v_qse_V = v_q;
  out.theta_e_rad = s.theta_e_rad;
  out.omega_e_rad_per_s = omega_e;

  real_t th = s.theta_e_rad + d_th;
  if (th > kPi) th -= kTwoPi;
  if (th < -kPi) th += kTwoPi;
  s.theta_e_rad = th;
  s.cos_theta_e = c * cd - sn * sd;
  s.sin_theta_e = sn * cd + c * sd;
  if (++s.ticks_since_resync >= kResyncTicks) s.ticks_since_resync = 0;
}

inline VectorControlOut vector_control_step(const CurrentLoopGains& g, VectorControlState& s,
                                            const VectorControlIn& in, real_t dt_s) noexcept {
  VectorControlOut out;
  vector_control_step(g, s, in, dt_s, out);
  return out;
}

}  // namespace smc::control
