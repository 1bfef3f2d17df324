#include "model/exp_stepper.h"

#include <Eigen/Dense>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

namespace smc::model {

namespace {
using Vec6 = Eigen::Matrix<double, 6, 1>;

Vec6 to_vec(const MachineCurrents<double>& m) {
  Vec6 v;
  v << m.i_ds_A, m.i_qs_A, m.i_dr_A, m.i_qr_A, m.i_dm_A, m.i_qm_A;
  return v;
}

MachineCurrents<double> unit(int j) {
  MachineCurrents<double> e;
  double* f[] = {&e.i_ds_A, &e.i_qs_A, &e.i_dr_A, &e.i_qr_A, &e.i_dm_A, &e.i_qm_A};
  *f[j] = 1.0;
  return e;
}

bool same_machine(const MachineConstants<double>& a, const MachineConstants<double>& b) {
  return a.R_s_Ohm == b.R_s_Ohm && a.L_ls_H == b.L_ls_H && a.L_m_H == b.L_m_H && a.L_lr_H == b.L_lr_H &&
         a.R_r_Ohm == b.R_r_Ohm && a.R_c_Ohm == b.R_c_Ohm && a.core_loss == b.core_loss;
}

// The tables of the last few machines used on this thread (no locking: one per thread).
std::shared_ptr<ExpStepper::Table> table_for(const MachineConstants<double>& mc, double h, double dw) {
  thread_local std::vector<std::shared_ptr<ExpStepper::Table>> recent;
  for (const auto& t : recent)
    if (t->h_s == h && t->d_omega == dw && same_machine(t->mc, mc)) return t;
  if (recent.size() >= 4) recent.erase(recent.begin());
  recent.push_back(std::make_shared<ExpStepper::Table>(ExpStepper::Table{mc, h, dw, {}}));
  return recent.back();
}

}  // namespace

ExpStepper::ExpStepper(const PlantParams& p, double h_s, double d_omega_re_rad_per_s)
    : h_s_(h_s),
      d_omega_(d_omega_re_rad_per_s),
      table_(table_for(machine_constants<double>(p), h_s, d_omega_re_rad_per_s)) {}

const ExpStepper::Node& ExpStepper::node(long k) const {
  auto& nodes = table_->nodes;
  const auto& mc_ = table_->mc;
  const auto it = nodes.find(k);
  if (it != nodes.end()) return it->second;
  // A and B from the model's own derivative: it is linear in the currents and the voltage at a
  // fixed speed, so unit vectors give exact columns (one definition of the equations).
  const double w = static_cast<double>(k) * d_omega_;
  Eigen::Matrix<double, 8, 8> M = Eigen::Matrix<double, 8, 8>::Zero();
  for (int j = 0; j < 6; ++j) M.block<6, 1>(0, j) = to_vec(machine_derivative(mc_, unit(j), 0.0, 0.0, w));
  M.block<6, 1>(0, 6) = to_vec(machine_derivative(mc_, MachineCurrents<double>{}, 1.0, 0.0, w));
  M.block<6, 1>(0, 7) = to_vec(machine_derivative(mc_, MachineCurrents<double>{}, 0.0, 1.0, w));
  // exp([[A, B], [0, 0]] h) = [[Phi, Gamma], [0, I]]
  const Eigen::Matrix<double, 8, 8> E = (M * h_s_).exp();
  Node n;
  for (int c = 0; c < 8; ++c)
    for (int r = 0; r < 6; ++r) n.m[c * 6 + r] = E(r, c);
  return nodes.emplace(k, n).first->second;
}

void ExpStepper::step_electrical(MachineCurrents<double>& i, double omega_re, double v_ds_V,
                                 double v_qs_V) const {
  const double pos = omega_re / d_omega_;
  const double fl = std::floor(pos);
  const long k = static_cast<long>(fl);
  const double f = pos - fl;
  if (cached_a_ == nullptr || k != cached_k_) {
    cached_a_ = &node(k);
    cached_b_ = &node(k + 1);
    cached_k_ = k;
  }
  Eigen::Matrix<double, 8, 1> x;
  x << i.i_ds_A, i.i_qs_A, i.i_dr_A, i.i_qr_A, i.i_dm_A, i.i_qm_A, v_ds_V, v_qs_V;
  using Mat = Eigen::Map<const Eigen::Matrix<double, 6, 8>, Eigen::Aligned16>;
  const Vec6 ya = Mat(cached_a_->m) * x;
  const Vec6 y = ya + f * (Mat(cached_b_->m) * x - ya);
  i = {y[0], y[1], y[2], y[3], y[4], y[5]};
}

void ExpStepper::step(PlantState<double>& x, const PlantConstants<double>& c,
                      const PlantInput<double>& u) const {
  const double h = h_s_;
  const double J = c.J_total_kg_m2;
  const double Te0 = air_gap_torque_N_m(c.machine, x.i);
  const double w0 = x.omega_r_rad_per_s;
  // Friction once per step, at the step's start: it changes little over 100 us (its stiffest part,
  // the smooth Coulomb sign near zero speed, has a time constant of J*delta/(Fc+Fs) ~ 0.7 ms).
  const double Tf = c.lock_speed ? 0.0 : friction_terms(*c.params, w0).total_N_m();
  const double w_mid = c.lock_speed ? w0 : w0 + 0.5 * h * (Te0 - Tf - u.T_load_N_m) / J;
  step_electrical(x.i, c.machine.pole_pairs * w_mid, u.v_ds_V, u.v_qs_V);
  if (!c.lock_speed) {
    const double Te1 = air_gap_torque_N_m(c.machine, x.i);
    x.omega_r_rad_per_s = w0 + h * (0.5 * (Te0 + Te1) - Tf - u.T_load_N_m) / J;
  }
  x.theta_r_rad += 0.5 * h * (w0 + x.omega_r_rad_per_s);
}

}  // namespace smc::model
