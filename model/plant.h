#pragma once
// The whole plant: machine (eq. 1) + torque (eq. 2) + mechanics with friction (eqs. 2-4).
//
// Inputs (PlantInput): stator voltages v_ds, v_qs [V] in the stationary frame, load torque [N m]
//   (positive opposes positive rotation), added inertia of the load [kg m^2].
// State (PlantState): the six machine currents [A], omega_r [rad/s mech.], theta_r [rad mech.].
//   J dw/dt = Te - T_fric(w) - T_load,  dtheta/dt = w.   With lock_speed the speed is held.
// plant_derivative is pure; integration lives in integrator.h and is driven by model::Plant.
#include "model/friction.h"
#include "model/machine.h"

namespace smc::model {

template <typename T>
struct PlantState {
  using scalar = T;
  MachineCurrents<T> i;
  T omega_r_rad_per_s{};
  T theta_r_rad{};
};

template <typename T>
struct PlantInput {
  T v_ds_V{};
  T v_qs_V{};
  T T_load_N_m{};
};

template <typename T>
struct PlantConstants {
  MachineConstants<T> machine;
  T J_total_kg_m2;
  bool lock_speed;  ///< hold omega_r (steady-state experiments at a given slip)
  const PlantParams* params;
};

template <typename T>
PlantConstants<T> plant_constants(const PlantParams& p, double J_added_kg_m2 = 0.0, bool lock_speed = false) {
  return {machine_constants<T>(p), T(p.J_kg_m2 + J_added_kg_m2), lock_speed, &p};
}

// Vector-space operations, so generic integrators can combine states.
template <typename T>
MachineCurrents<T> operator+(const MachineCurrents<T>& a, const MachineCurrents<T>& b) {
  return {a.i_ds_A + b.i_ds_A, a.i_qs_A + b.i_qs_A, a.i_dr_A + b.i_dr_A,
          a.i_qr_A + b.i_qr_A, a.i_dm_A + b.i_dm_A, a.i_qm_A + b.i_qm_A};
}
template <typename T>
MachineCurrents<T> operator*(T k, const MachineCurrents<T>& a) {
  return {k * a.i_ds_A, k * a.i_qs_A, k * a.i_dr_A, k * a.i_qr_A, k * a.i_dm_A, k * a.i_qm_A};
}
template <typename T>
PlantState<T> operator+(const PlantState<T>& a, const PlantState<T>& b) {
  return {a.i + b.i, a.omega_r_rad_per_s + b.omega_r_rad_per_s, a.theta_r_rad + b.theta_r_rad};
}
template <typename T>
PlantState<T> operator*(T k, const PlantState<T>& a) {
  return {k * a.i, k * a.omega_r_rad_per_s, k * a.theta_r_rad};
}

template <typename T>
PlantState<T> plant_derivative(const PlantConstants<T>& c, const PlantState<T>& x, const PlantInput<T>& u) {
  PlantState<T> d;
  const T omega_re = c.machine.pole_pairs * x.omega_r_rad_per_s;
  d.i = machine_derivative(c.machine, x.i, u.v_ds_V, u.v_qs_V, omega_re);
  if (!c.lock_speed) {
    const T Te = air_gap_torque_N_m(c.machine, x.i);
    const T Tf = friction_terms(*c.params, x.omega_r_rad_per_s).total_N_m();
    d.omega_r_rad_per_s = (Te - Tf - u.T_load_N_m) / c.J_total_kg_m2;
  }
  d.theta_r_rad = x.omega_r_rad_per_s;
  return d;
}

/// Consistent initial magnetising currents for a state whose i_s, i_r were set: i_m = i_s + i_r.
template <typename T>
void settle_magnetising(PlantState<T>& x) {
  x.i.i_dm_A = x.i.i_ds_A + x.i.i_dr_A;
  x.i.i_qm_A = x.i.i_qs_A + x.i.i_qr_A;
}

}  // namespace smc::model
