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
// Tables are kept per thread for the last few machines, so repeated runs of one machine (sweeps,
// live tuning) reuse them; a run on a new machine computes the nodes it visits (~3 us each).
// Mechanics: the speed at the step's mid-point (predicted) freezes omega_re; the speed is then
// advanced with the trapezoidal mean of the torque at both ends and the friction at the start, the
// position with the mean speed. The result is checked against RK4 at 1 us (tests, smc-sim bench).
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

  /// The electrical part alone at a given electrical speed (for tests).
  void step_electrical(MachineCurrents<double>& i, double omega_re, double v_ds_V, double v_qs_V) const;

  double step_s() const { return h_s_; }
  std::size_t nodes_computed() const { return table_->nodes.size(); }

  // Column-major [Phi | Gamma]: 8 columns of 6 (state order ds, qs, dr, qr, dm, qm), so that
  // y = sum_c col_c * x_c vectorises over the rows.
  struct Node {
    alignas(16) double m[48];
  };
  struct Table {
    MachineConstants<double> mc;
    double h_s, d_omega;
    std::unordered_map<long, Node> nodes;  // references stay valid across inserts
  };

 private:
  const Node& node(long k) const;

  double h_s_;
  double d_omega_;
  std::shared_ptr<Table> table_;
  mutable long cached_k_ = 0;  // the cell used last: its two nodes without a map look-up
  mutable const Node* cached_a_ = nullptr;
  mutable const Node* cached_b_ = nullptr;
};

}  // namespace smc::model
