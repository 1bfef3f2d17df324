#pragma once
// Exact-discretisation stepper for the plant at a fixed step h, the default integrator of the
// closed-loop simulation.
//
// Why: the core-loss mode (lambda ~ -1.33e5 1/s) limits explicit methods to h < 21 us, yet the
// electrical equations are linear in the currents for a given speed and the inverter holds its
// voltage over each current-loop period. With omega_re frozen over a step,
//   x_{n+1} = Phi(omega_re) x_n + Gamma(omega_re) v,   Phi = exp(A h),  Gamma = int_0^h exp(A t) dt B,
// is exact for any stiffness. Phi and Gamma are computed (Pade matrix exponential) on a grid of
// electrical speeds, lazily, and interpolated linearly; the interpolation error is second order in
// the grid spacing and negligible at the default 0.25 rad/s (measured in tests/model).
// The stationary-frame equations are rotation invariant (the speed enters as j*omega_re on complex
// d + jq vectors), so [Phi | Gamma] is a complex 3x4 matrix: each 2x2 block is [[a, -b], [b, a]].
// Each grid cell keeps those 12 complex entries at its lower node and their increment to the upper
// node; a step forms (z + f dz) x as z x + f (dz x), two complex 3x4 products (24 distinct numbers
// each, against 48 in a real 6x8 product) of which only the final multiply-add waits for f.
// Tables are kept per thread for the last few machines, so repeated runs of one machine (sweeps,
// live tuning) reuse them; a run on a new machine computes the nodes it visits (~3 us each).
// Mechanics: the speed at the step's mid-point (predicted) freezes omega_re; the speed is then
// advanced with the trapezoidal mean of the torque at both ends and the friction at the start, the
// position with the mean speed. The result is checked against RK4 at 1 us (tests, smc-sim bench).
#include <cmath>
#include <limits>
#include <memory>
#include <unordered_map>

#include "model/plant.h"

namespace smc::model {

class ExpStepper {
 public:
  /// h_s: the fixed step; d_omega_re: grid spacing of the electrical speed [rad/s].
  ExpStepper(const PlantParams& p, double h_s, double d_omega_re_rad_per_s = 0.25);

  /// One step of h with the voltage held and a load torque: the mechanics use friction of `params`.
  void step(PlantState<double>& x, const PlantConstants<double>& c, const PlantInput<double>& u) const;
  /// The same step with the friction torque at the step's start given by the caller, who has it at
  /// hand: T_fric_N_m = friction_terms(*c.params, x.omega_r_rad_per_s).total_N_m() (unused with
  /// lock_speed).
  void step(PlantState<double>& x, const PlantConstants<double>& c, const PlantInput<double>& u,
            double T_fric_N_m) const;

  /// The factors of a step that depend only on h and the constants c (a division among them).
  struct Factors {
    double h_J, k_pos, k_acc, half_h_J, half_h;  ///< h/J, p/d_omega, (h/2J) p/d_omega, h/2J, h/2
    bool lock_speed;
  };
  Factors factors(const PlantConstants<double>& c) const;
  /// The same step for a caller that steps often: f = factors(c), formed once; Te_N_m is the air-gap
  /// torque of x.i on entry (the last step's result, so it is not formed twice) and of the new
  /// currents on return. The same numbers as the step above.
  void step(PlantState<double>& x, const PlantConstants<double>& c, const Factors& f,
            const PlantInput<double>& u, double T_fric_N_m, double& Te_N_m) const;

  /// The electrical part alone at a given electrical speed (for tests).
  void step_electrical(MachineCurrents<double>& i, double omega_re, double v_ds_V, double v_qs_V) const;

  double step_s() const { return h_s_; }
  /// Grid nodes whose matrix exponential has been computed (in this thread's table for the machine).
  std::size_t nodes_computed() const { return table_->nodes.size(); }

  /// [Phi | Gamma] of one node as complex entries: element (r, c) of the 3x4 complex matrix (rows
  /// and columns s, r, m, then the voltage column) is (re, im) at index 2 * (4 r + c).
  struct Node {
    alignas(16) double z[24];
  };
  /// One grid cell [k, k + 1]: the entries at node k and their increment to node k + 1, and both
  /// times j (each (a, b) as (-b, a)), so a complex product needs no shuffle (advance_currents).
  struct Cell {
    alignas(16) double z[24];
    alignas(16) double dz[24];
    alignas(16) double jz[24];
    alignas(16) double jdz[24];
  };
  struct Table {
    MachineConstants<double> mc;
    double h_s, d_omega;
    std::unordered_map<long, Node> nodes;  // references stay valid across inserts
    std::unordered_map<long, Cell> cells;
  };

 private:
  const Node& node(long k) const;
  const Cell& cell(long k) const;
  /// The electrical step at grid position pos = omega_re / d_omega. pos_guess, any number near pos
  /// that is known sooner, is tried for the cell first (the result does not depend on it).
  void advance_currents(MachineCurrents<double>& i, double pos, double pos_guess, double v_ds_V,
                        double v_qs_V) const;

  double h_s_;
  double d_omega_;
  std::shared_ptr<Table> table_;
  mutable long cached_k_ = 0;  // the cell used last, without a map look-up
  mutable const Cell* cached_ = nullptr;
};

namespace exp_stepper_detail {
// floor(x) by truncation, for |x| < 1e15: std::floor is a libm call or a long sequence without SSE4.1.
inline long floor_long(double x) {
  const long k = static_cast<long>(x);
  return static_cast<double>(k) > x ? k - 1 : k;
}
// Two doubles in one SSE2 register (GCC/Clang vector extension; the operations are lane-wise IEEE).
typedef double P2 __attribute__((vector_size(16)));
}  // namespace exp_stepper_detail

inline void ExpStepper::advance_currents(MachineCurrents<double>& i, double pos, double pos_guess,
                                         double v_ds_V, double v_qs_V) const {
  using exp_stepper_detail::floor_long;
  using exp_stepper_detail::P2;
  if (!(std::abs(pos) < 1e15 && std::abs(pos_guess) < 1e15))
      [[unlikely]] {  // a diverged speed: the currents fail
    const double nan = std::numeric_limits<double>::quiet_NaN();
    i = {nan, nan, nan, nan, nan, nan};
    return;
  }
  // y = (z + f dz) x = z x + f (dz x): both products are formed from the state and the cell alone,
  // so only the last multiply-add waits for f, i.e. for the friction (an exp of the speed) and the
  // torque: the tick-to-tick chain is shorter than with the interpolated matrix formed first.
  // On complex numbers, a row's sum of p (u + jv) is sum p u + sum (j p) v: as packets (re, im) of two,
  // with j p = (-b, a) stored in the cell, each row is two sums of real multiples (pairwise: a short
  // chain) and no shuffle.
  const double xs[8] = {i.i_ds_A, i.i_qs_A, i.i_dr_A, i.i_qr_A, i.i_dm_A, i.i_qm_A, v_ds_V, v_qs_V};
  const auto row = [&xs](const double* m, const double* jm) {
    const P2* p = reinterpret_cast<const P2*>(m);
    const P2* jp = reinterpret_cast<const P2*>(jm);
    const auto x = [&xs](int j) { return P2{xs[j], xs[j]}; };
    const P2 su = (p[0] * x(0) + p[1] * x(2)) + (p[2] * x(4) + p[3] * x(6));
    const P2 sv = (jp[0] * x(1) + jp[1] * x(3)) + (jp[2] * x(5) + jp[3] * x(7));
    return su + sv;
  };
  P2 zx[3], dx[3];
  const auto products = [&](long k) {
    if (cached_ == nullptr || k != cached_k_) [[unlikely]] {
      cached_ = &cell(k);
      cached_k_ = k;
    }
    for (int r = 0; r < 3; ++r) {
      zx[r] = row(cached_->z + 8 * r, cached_->jz + 8 * r);
      dx[r] = row(cached_->dz + 8 * r, cached_->jdz + 8 * r);
    }
  };
  // The cell is floor(pos). It is taken from the guess, known earlier, and kept when pos lies in it:
  // 0 <= pos - k < 1 in floating point implies k = floor(pos), and f is then the same number.
  long k = floor_long(pos_guess);
  products(k);
  double f = pos - static_cast<double>(k);
  if (!(f >= 0.0 && f < 1.0)) [[unlikely]] {
    k = floor_long(pos);
    f = pos - static_cast<double>(k);
    products(k);
  }
  const P2 fp = {f, f};
  double y[6];
  for (int r = 0; r < 3; ++r) {
    const P2 yr = zx[r] + fp * dx[r];
    y[2 * r] = yr[0];
    y[2 * r + 1] = yr[1];
  }
  i = {y[0], y[1], y[2], y[3], y[4], y[5]};
}

// Inline: the closed loop calls it every tick.
inline ExpStepper::Factors ExpStepper::factors(const PlantConstants<double>& c) const {
  Factors f;
  f.h_J = h_s_ / c.J_total_kg_m2;
  f.k_pos = c.machine.pole_pairs / d_omega_;
  f.k_acc = 0.5 * f.h_J * f.k_pos;
  f.half_h_J = 0.5 * f.h_J;
  f.half_h = 0.5 * h_s_;
  f.lock_speed = c.lock_speed;
  return f;
}

inline void ExpStepper::step(PlantState<double>& x, const PlantConstants<double>& c, const Factors& f,
                             const PlantInput<double>& u, double T_fric_N_m, double& Te_N_m) const {
  const double Te0 = Te_N_m;
  const double w0 = x.omega_r_rad_per_s;
  // Friction once per step, at the step's start: it changes little over 100 us (its stiffest part,
  // the smooth Coulomb sign near zero speed, has a time constant of J*delta/(Fc+Fs) ~ 0.7 ms).
  const double Tf = T_fric_N_m;
  // Each step depends on the last one through the state, so its latency counts: the constant factors
  // are formed off that chain (Factors), no division is left on it, and the sums are ordered so that
  // the friction (an exp of the new speed) and the new torque enter last.
  //   grid position of omega_re(mid) = p w_mid / d_omega,   w_mid = w0 + (h/2J)(Te0 - Tf - T_load)
  const double pos_free = f.k_pos * w0 + f.k_acc * (Te0 - u.T_load_N_m);  // without the friction
  const double pos = f.lock_speed ? f.k_pos * w0 : pos_free - f.k_acc * Tf;
  // The friction moves the position by a fraction of a grid step: its cell is tried first.
  advance_currents(x.i, pos, f.lock_speed ? pos : pos_free, u.v_ds_V, u.v_qs_V);
  const double Te1 = air_gap_torque_N_m(c.machine, x.i);
  Te_N_m = Te1;
  if (!f.lock_speed) {
    // w1 = w0 + (h/J)((Te0 + Te1)/2 - Tf - T_load)
    const double w_known = w0 + f.h_J * (0.5 * Te0 - Tf - u.T_load_N_m);
    x.omega_r_rad_per_s = w_known + f.half_h_J * Te1;
  }
  x.theta_r_rad += f.half_h * (w0 + x.omega_r_rad_per_s);
}

inline void ExpStepper::step(PlantState<double>& x, const PlantConstants<double>& c,
                             const PlantInput<double>& u, double T_fric_N_m) const {
  double Te = air_gap_torque_N_m(c.machine, x.i);
  step(x, c, factors(c), u, T_fric_N_m, Te);
}

}  // namespace smc::model
