#pragma once
// Sixth-order induction machine in the stationary d-q frame with core loss Rc in parallel with Lm
// (paper eq. 1, spec section 1). Amplitude-invariant currents (phase-peak amperes).
//
// Inputs:  stator voltages v_ds, v_qs [V]; electrical rotor speed omega_re = p*omega_r [rad/s].
// States:  i_ds, i_qs (stator), i_dr, i_qr (rotor, referred), i_dm, i_qm (magnetising) [A].
// Outputs: the six derivatives [A/s]; air-gap torque (eq. 2) [N m].
//
//   di_dm/dt = (Rc/Lm)(i_ds + i_dr - i_dm)
//   di_ds/dt = (v_ds - Rs i_ds - Lm di_dm/dt) / Lls
//   di_dr/dt = (-Rr i_dr - Lm di_dm/dt - omega_re (Lm i_qm + Llr i_qr)) / Llr
//   (q axis alike, with +omega_re (Llr i_dr + Lm i_dm) in the rotor row)
//   Te = (3/2) p Lm (i_qm i_dr - i_dm i_qr)
//
// Rc = inf is the exact limit: i_m = i_s + i_r is then algebraic and the stator/rotor rows are
// solved through the 2x2 inductance matrix [[Ls, Lm], [Lm, Lr]] (the standard squirrel-cage model).
// Templates on the scalar type so the same equations run in single precision on a target.
#include <cmath>

#include "model/plant_params.h"

namespace smc::model {

/// The pole-pair factor of eq. 2 as the plant applies it: p, or 1 for the paper's literal eq. 2
/// (torque_includes_p = 0, judgement 1).
inline double torque_pole_factor(const PlantParams& p) {
  return p.torque_includes_p != 0.0 ? p.pole_pairs : 1.0;
}

template <typename T>
struct MachineConstants {
  T R_s_Ohm, L_ls_H, L_m_H, L_lr_H, R_r_Ohm, R_c_Ohm;
  T pole_pairs;
  T torque_factor;  ///< (3/2)*p*Lm, or (3/2)*Lm when the paper's literal eq. 2 is chosen
  bool core_loss;   ///< false when Rc is infinite
};

template <typename T>
MachineConstants<T> machine_constants(const PlantParams& p) {
  MachineConstants<T> c{};
  c.R_s_Ohm = T(p.R_s_Ohm);
  c.L_ls_H = T(p.L_ls_H);
  c.L_m_H = T(p.L_m_H);
  c.L_lr_H = T(p.L_lr_H);
  c.R_r_Ohm = T(effective_rotor_resistance_Ohm(p));
  c.core_loss = std::isfinite(p.R_c_Ohm);
  c.R_c_Ohm = c.core_loss ? T(p.R_c_Ohm) : T(0);
  c.pole_pairs = T(p.pole_pairs);
  c.torque_factor = T(1.5) * T(torque_pole_factor(p)) * T(p.L_m_H);
  return c;
}

/// Te per ampere of i*_qse at rotor-flux orientation with i*_dse = i_dse_A, an ideal current loop
/// and the flux built up: Kt = (3/2) p' (Lm^2/Lr) i_dse, p' as torque_pole_factor(). The one place
/// the model's torque constant is written (gain bounds, the DC-load note): it follows eq. 2 as
/// air_gap_torque_N_m() computes it.
inline double torque_constant_N_m_per_A(const PlantParams& p, double i_dse_A) {
  const double Lr = p.L_lr_H + p.L_m_H;
  return 1.5 * torque_pole_factor(p) * p.L_m_H * p.L_m_H / Lr * i_dse_A;
}

template <typename T>
struct MachineCurrents {
  T i_ds_A{}, i_qs_A{}, i_dr_A{}, i_qr_A{}, i_dm_A{}, i_qm_A{};
};

template <typename T>
MachineCurrents<T> machine_derivative(const MachineConstants<T>& c, const MachineCurrents<T>& x, T v_ds_V,
                                      T v_qs_V, T omega_re_rad_per_s) {
  MachineCurrents<T> d;
  // Rotor back-EMF terms: omega_re times the rotor flux linkage psi_r = Llr i_r + Lm i_m.
  const T psi_dr = c.L_lr_H * x.i_dr_A + c.L_m_H * x.i_dm_A;
  const T psi_qr = c.L_lr_H * x.i_qr_A + c.L_m_H * x.i_qm_A;
  const T e_dr = -omega_re_rad_per_s * psi_qr;
  const T e_qr = omega_re_rad_per_s * psi_dr;
  if (c.core_loss) {
    const T k = c.R_c_Ohm / c.L_m_H;
    d.i_dm_A = k * (x.i_ds_A + x.i_dr_A - x.i_dm_A);
    d.i_qm_A = k * (x.i_qs_A + x.i_qr_A - x.i_qm_A);
    d.i_ds_A = (v_ds_V - c.R_s_Ohm * x.i_ds_A - c.L_m_H * d.i_dm_A) / c.L_ls_H;
    d.i_qs_A = (v_qs_V - c.R_s_Ohm * x.i_qs_A - c.L_m_H * d.i_qm_A) / c.L_ls_H;
    d.i_dr_A = (-c.R_r_Ohm * x.i_dr_A - c.L_m_H * d.i_dm_A + e_dr) / c.L_lr_H;
    d.i_qr_A = (-c.R_r_Ohm * x.i_qr_A - c.L_m_H * d.i_qm_A + e_qr) / c.L_lr_H;
  } else {
    // [Ls Lm; Lm Lr] d/dt [i_s; i_r] = [v_s - Rs i_s; -Rr i_r + e_r]
    const T Ls = c.L_ls_H + c.L_m_H;
    const T Lr = c.L_lr_H + c.L_m_H;
    const T det = Ls * Lr - c.L_m_H * c.L_m_H;
    const T a_d = v_ds_V - c.R_s_Ohm * x.i_ds_A;
    const T a_q = v_qs_V - c.R_s_Ohm * x.i_qs_A;
    const T b_d = -c.R_r_Ohm * x.i_dr_A + e_dr;
    const T b_q = -c.R_r_Ohm * x.i_qr_A + e_qr;
    d.i_ds_A = (Lr * a_d - c.L_m_H * b_d) / det;
    d.i_qs_A = (Lr * a_q - c.L_m_H * b_q) / det;
    d.i_dr_A = (Ls * b_d - c.L_m_H * a_d) / det;
    d.i_qr_A = (Ls * b_q - c.L_m_H * a_q) / det;
    d.i_dm_A = d.i_ds_A + d.i_dr_A;
    d.i_qm_A = d.i_qs_A + d.i_qr_A;
  }
  return d;
}

/// Air-gap torque, eq. 2 with the pole-pair factor: Te = (3/2) p Lm (i_qm i_dr - i_dm i_qr).
template <typename T>
T air_gap_torque_N_m(const MachineConstants<T>& c, const MachineCurrents<T>& x) {
  return c.torque_factor * (x.i_qm_A * x.i_dr_A - x.i_dm_A * x.i_qr_A);
}

}  // namespace smc::model
