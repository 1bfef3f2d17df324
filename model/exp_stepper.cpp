#include "model/exp_stepper.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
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
  recent.push_back(std::make_shared<ExpStepper::Table>(ExpStepper::Table{mc, h, dw, {}, {}}));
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
  // Each 2x2 block is [[a, -b], [b, a]] (a + jb) to rounding; the mean of both copies is kept.
  Node n;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      n.z[2 * (4 * r + c)] = 0.5 * (E(2 * r, 2 * c) + E(2 * r + 1, 2 * c + 1));
      n.z[2 * (4 * r + c) + 1] = 0.5 * (E(2 * r + 1, 2 * c) - E(2 * r, 2 * c + 1));
    }
  return nodes.emplace(k, n).first->second;
}

const ExpStepper::Cell& ExpStepper::cell(long k) const {
  auto& cells = table_->cells;
  const auto it = cells.find(k);
  if (it != cells.end()) return it->second;
  const Node& a = node(k);
  const Node& b = node(k + 1);
  Cell c;
  for (int j = 0; j < 24; ++j) {
    c.z[j] = a.z[j];
    c.dz[j] = b.z[j] - a.z[j];
  }
  for (int j = 0; j < 24; j += 2) {  // j (a + jb) = -b + ja
    c.jz[j] = -c.z[j + 1];
    c.jz[j + 1] = c.z[j];
    c.jdz[j] = -c.dz[j + 1];
    c.jdz[j + 1] = c.dz[j];
  }
  return cells.emplace(k, c).first->second;
}

void ExpStepper::step_electrical(MachineCurrents<double>& i, double omega_re, double v_ds_V,
                                 double v_qs_V) const {
  const double pos = omega_re / d_omega_;
  advance_currents(i, pos, pos, v_ds_V, v_qs_V);
}

void ExpStepper::step(PlantState<double>& x, const PlantConstants<double>& c,
                      const PlantInput<double>& u) const {
  step(x, c, u, c.lock_speed ? 0.0 : friction_terms(*c.params, x.omega_r_rad_per_s).total_N_m());
}

}  // namespace smc::model
