#pragma once
// The project's plant for a target's control interrupt: header-only, heap-free, templated on the
// scalar T (float on a Cortex-M4F: no double in the per-tick path).
//
// Inputs per step:  the stationary-frame voltage command v_ds, v_qs [V] of the drive, held over the
//   step h, and the time of the step's mid-point t_mid [s] (where the load torque is sampled, as
//   ClosedLoop::tick does at t + Tc/2).
// Outputs: what a drive's sensors read (i_ds, i_qs [A], theta_r [rad], omega_r [rad/s], V_dc [V])
//   and, for telemetry and tests, the full PlantState, Te, the friction and load torque of the last
//   step and the applied voltage.
// One step, the scheme of ClosedLoop::advance_plant with ExpStepper::step:
//   v = v_cmd limited to |v| <= V_dc/sqrt(3), direction kept (average_inverter);
//   T_f = T_fric(w0) (friction.h, once per step), T_L = T_load(t_mid) (load.h's formula);
//   w_mid = w0 + (h/2J)(Te0 - T_f - T_L) freezes omega_re = p w_mid for the exact electrical step
//   (embedded_exp.h); w1 = w0 + (h/J)((Te0 + Te1)/2 - T_f - T_L), theta1 = theta0 + h (w0 + w1)/2.
// Load conditions: nominal (T_L = 0), high inertia (T_L = 0, J = J_machine + J_added) and the DC-motor
//   load T_L = T0 ramp(t) (1 + r sin(2 pi f_r t)), ramp = clamp((t - t_ramp0)/t_ramp, 0, 1) (a step
//   at t_ramp0 when t_ramp = 0). The user torque profile (a std::vector on the desktop) is refused.
// Start: prefluxed at rest like ClosedLoop::initialise, i_ds = i*_dse, i_r = 0, i_m = i_s.
// configure() builds the table (not for the tick); step() allocates nothing and, for T = float,
// uses no double (checked by the tests with the cross compiler). The speed lock of PlantConstants
// (steady-state experiments) is not offered.
// Cost of a step (DC load, unclipped, no node crossed): ~190 flops (145 of them the interpolation
// and the complex 3x4 product), 2 divisions, one expf (Stribeck) and one sinf (ripple). Crossing a
// grid node adds 24 subtractions; a clipped command a square root, a division and 2 products; a
// node computed out of range (OutOfRange::compute) ~4000 flops.
// RAM of EmbeddedPlant<float> with the default 401-node table: 39.4 kB (38.5 kB of nodes).
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "model/embedded_exp.h"
#include "model/friction.h"
#include "model/load.h"  // LoadParams only: nothing of load.cpp is called
#include "model/plant.h"

namespace smc::model {

/// The load torque formula of load.h, decoded once; T_L(t) without the heap.
template <typename T>
struct EmbeddedLoad {
  bool dc_load = false;
  T T0_N_m{}, ripple_ratio{}, ripple_rad_per_s{}, ramp_start_s{}, ramp_duration_s{};
};

/// Returns false for a condition without a heap-free form (the user torque profile).
template <typename T>
bool make_embedded_load(const LoadParams& p, EmbeddedLoad<T>& out) {
  out = EmbeddedLoad<T>{};
  const int condition = static_cast<int>(p.condition);
  if (condition == static_cast<int>(LoadCondition::user_profile)) return false;
  if (condition != static_cast<int>(LoadCondition::dc_load)) return true;  // nominal, high inertia
  out.dc_load = true;
  out.T0_N_m = T(p.T0_N_m);
  out.ripple_ratio = T(p.ripple_ratio);
  out.ripple_rad_per_s = T(2.0 * std::numbers::pi * p.ripple_Hz);  // as load.cpp groups it
  out.ramp_start_s = T(p.ramp_start_s);
  out.ramp_duration_s = T(p.ramp_duration_s);
  return true;
}

/// load_torque_N_m() of load.cpp for the conditions above, with its operations in its order.
template <typename T>
T embedded_load_torque_N_m(const EmbeddedLoad<T>& l, T t_s) {
  if (!l.dc_load) return T(0);
  T ramp;
  if (l.ramp_duration_s <= T(0)) {
    ramp = t_s >= l.ramp_start_s ? T(1) : T(0);
  } else {
    const T r = (t_s - l.ramp_start_s) / l.ramp_duration_s;
    ramp = r < T(0) ? T(0) : (r > T(1) ? T(1) : r);
  }
  return l.T0_N_m * ramp * (T(1) + l.ripple_ratio * std::sin(l.ripple_rad_per_s * t_s));
}

struct EmbeddedPlantOptions {
  double V_dc_V = 300.0;                ///< DC link (spec 6)
  double h_s = 1e-4;                    ///< the step: one current-loop period
  double i_dse_A = 8.8;                 ///< prefluxed start, i_ds = i*_dse (0: unfluxed at rest)
  double omega_r_max_rad_per_s = 25.0;  ///< largest mechanical speed expected: sizes the table
  double d_omega_re_rad_per_s = 0.25;   ///< grid spacing, ExpStepper's default
  OutOfRange out_of_range = OutOfRange::compute;
};

enum class EmbeddedConfigure : std::uint8_t {
  ok,
  bad_options,      ///< h, V_dc, the speed range or the grid spacing not positive and finite
  table_too_small,  ///< the speed range needs more nodes than Capacity
  unsupported_load  ///< user torque profile
};

/// PhiMinusI: the table's storage form (embedded_exp.h), by default the accurate one for T.
template <typename T, std::size_t Capacity = kPaperTableNodes,
          bool PhiMinusI = (std::numeric_limits<T>::digits < 53)>
class EmbeddedPlant {
 public:
  using Table = ExactStepTable<T, Capacity, PhiMinusI>;

  /// Builds the table (Capacity exponentials, computed in C) and sets the prefluxed start.
  template <typename C = double>
  [[nodiscard]] EmbeddedConfigure configure(const PlantParams& plant, const LoadParams& load,
                                            const EmbeddedPlantOptions& opt = {}) {
    configured_ = false;
    if (!(opt.V_dc_V > 0.0 && opt.V_dc_V < 1e6 && opt.i_dse_A >= -1e3 && opt.i_dse_A <= 1e3))
      return EmbeddedConfigure::bad_options;
    if (!make_embedded_load(load, load_)) return EmbeddedConfigure::unsupported_load;
    const double w_re_max = plant.pole_pairs * opt.omega_r_max_rad_per_s;
    if (!(opt.h_s > 0.0 && opt.h_s < 1.0 && opt.d_omega_re_rad_per_s > 0.0 && w_re_max >= 0.0 &&
          w_re_max / opt.d_omega_re_rad_per_s < 1e8))
      return EmbeddedConfigure::bad_options;
    if (!table_.template build<C>(plant, opt.h_s, w_re_max, opt.d_omega_re_rad_per_s, opt.out_of_range))
      return EmbeddedConfigure::table_too_small;
    mc_ = table_.machine();
    fric_ = friction_coefficients<T>(plant);
    J_kg_m2_ = T(plant.J_kg_m2 + load.J_added_kg_m2);
    V_dc_V_ = T(opt.V_dc_V);
    // average_inverter's limit and its rounding tolerance, formed as it forms them.
    const double limit = opt.V_dc_V / std::sqrt(3.0);
    v_lim_V_ = T(limit);
    v_lim2_V2_ = T(limit * limit * (1.0 + 2e-12));
    h_s_ = T(opt.h_s);
    i_dse_A_ = T(opt.i_dse_A);
    // ExpStepper::step's factors, grouped as it groups them.
    h_J_ = h_s_ / J_kg_m2_;
    k_pos_ = mc_.pole_pairs / T(opt.d_omega_re_rad_per_s);
    k_acc_ = T(0.5) * h_J_ * k_pos_;
    half_h_J_ = T(0.5) * h_J_;
    half_h_ = T(0.5) * h_s_;
    configured_ = true;
    reset();
    return EmbeddedConfigure::ok;
  }

  /// Back to the prefluxed start at rest (theta = 0); the table is kept.
  void reset() {
    x_ = PlantState<T>{};
    x_.i.i_ds_A = i_dse_A_;
    settle_magnetising(x_);
    v_applied_ds_V_ = v_applied_qs_V_ = T_fric_N_m_ = T_load_N_m_ = T(0);
    saturated_ = false;
  }

  /// Any state (tests, or a start other than the prefluxed one).
  void set_state(const PlantState<T>& x) { x_ = x; }

  /// One step of h: inverter -> exact electrical step -> mechanics. t_mid_s: the step's mid-point.
  void step(T v_ds_cmd_V, T v_qs_cmd_V, T t_mid_s) {
    // Average inverter: squared magnitudes, no square root on the unclipped path.
    T v_ds = v_ds_cmd_V, v_qs = v_qs_cmd_V;
    const T mag2 = v_ds * v_ds + v_qs * v_qs;
    saturated_ = !(mag2 <= v_lim2_V2_);
    if (saturated_) {
      const T k = v_lim_V_ / std::sqrt(mag2);
      v_ds = k * v_ds;
      v_qs = k * v_qs;
    }
    v_applied_ds_V_ = v_ds;
    v_applied_qs_V_ = v_qs;
    const T Tf = friction_terms(fric_, x_.omega_r_rad_per_s).total_N_m();
    const T TL = embedded_load_torque_N_m(load_, t_mid_s);
    T_fric_N_m_ = Tf;
    T_load_N_m_ = TL;
    // ExpStepper::step: its mechanics operation for operation (the electrical step to rounding).
    const T Te0 = air_gap_torque_N_m(mc_, x_.i);
    const T w0 = x_.omega_r_rad_per_s;
    const T pos_free = k_pos_ * w0 + k_acc_ * (Te0 - TL);
    const T pos = pos_free - k_acc_ * Tf;
    table_.advance(x_.i, pos, v_ds, v_qs);
    const T Te1 = air_gap_torque_N_m(mc_, x_.i);
    const T w_known = w0 + h_J_ * (T(0.5) * Te0 - Tf - TL);
    x_.omega_r_rad_per_s = w_known + half_h_J_ * Te1;
    x_.theta_r_rad += half_h_ * (w0 + x_.omega_r_rad_per_s);
  }

  // What a drive's sensors read.
  T i_ds_A() const { return x_.i.i_ds_A; }
  T i_qs_A() const { return x_.i.i_qs_A; }
  T theta_r_rad() const { return x_.theta_r_rad; }
  T omega_r_rad_per_s() const { return x_.omega_r_rad_per_s; }
  T V_dc_V() const { return V_dc_V_; }

  // Telemetry and tests.
  const PlantState<T>& state() const { return x_; }
  T Te_N_m() const { return air_gap_torque_N_m(mc_, x_.i); }
  T T_fric_N_m() const { return T_fric_N_m_; }  ///< of the last step (at its start)
  T T_load_N_m() const { return T_load_N_m_; }  ///< of the last step (at its mid-point)
  T v_ds_applied_V() const { return v_applied_ds_V_; }
  T v_qs_applied_V() const { return v_applied_qs_V_; }
  bool inverter_saturated() const { return saturated_; }  ///< the last command was clipped
  T J_total_kg_m2() const { return J_kg_m2_; }
  T step_s() const { return h_s_; }
  bool configured() const { return configured_; }
  const Table& table() const { return table_; }
  Table& table() { return table_; }  ///< counters can be cleared

 private:
  Table table_{};
  MachineConstants<T> mc_{};
  FrictionCoefficients<T> fric_{};
  EmbeddedLoad<T> load_{};
  PlantState<T> x_{};
  T J_kg_m2_{}, V_dc_V_{}, v_lim_V_{}, v_lim2_V2_{}, h_s_{}, i_dse_A_{};
  T h_J_{}, k_pos_{}, k_acc_{}, half_h_J_{}, half_h_{};
  T v_applied_ds_V_{}, v_applied_qs_V_{}, T_fric_N_m_{}, T_load_N_m_{};
  bool saturated_ = false;
  bool configured_ = false;
};

}  // namespace smc::model
