// Test 1: with Rc -> inf the core-loss model reduces to the standard squirrel-cage model.
// The reference here is written independently, in other state variables (stator current and
// rotor flux linkage, complex stationary frame), with its own RK4 and friction:
//   d psi_r/dt = -(Rr/Lr)(psi_r - Lm i_s) + j w_re psi_r
//   sigma Ls di_s/dt = v_s - Rs i_s - (Lm/Lr) d psi_r/dt
//   Te = (3/2) p (Lm/Lr) Im(conj(psi_r) i_s)
#include <QTest>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "model/experiments.h"

using namespace smc::model;
using cd = std::complex<double>;

namespace {

struct RefState {
  cd i_s, psi_r;
  double w, th;
};
RefState operator+(const RefState& a, const RefState& b) {
  return {a.i_s + b.i_s, a.psi_r + b.psi_r, a.w + b.w, a.th + b.th};
}
RefState operator*(double k, const RefState& a) {
  return {k * a.i_s, k * a.psi_r, k * a.w, k * a.th};
}

struct Reference {
  double Rs, Rr, Ls, Lr, Lm, sigma, p, J;
  PlantParams fp;  // friction coefficients only
  double friction(double w) const {
    const double sg = w / (std::abs(w) + fp.delta_fric_rad_per_s);
    return fp.F_v_N_m_s_per_rad * w + fp.F_w_N_m_s2_per_rad2 * w * std::abs(w) +
           (fp.F_c_N_m + fp.F_s_N_m * std::exp(-fp.F_st * w * w)) * sg;
  }
  double torque(const RefState& x) const { return 1.5 * p * Lm / Lr * std::imag(std::conj(x.psi_r) * x.i_s); }
  RefState deriv(double t, const RefState& x, double Vpk, double f) const {
    const cd v = std::polar(Vpk, 2 * std::numbers::pi * f * t);
    const cd dpsi = -(Rr / Lr) * (x.psi_r - Lm * x.i_s) + cd(0, p * x.w) * x.psi_r;
    const cd di = (v - Rs * x.i_s - (Lm / Lr) * dpsi) / (sigma * Ls);
    return {di, dpsi, (torque(x) - friction(x.w)) / J, x.w};
  }
};

}  // namespace

class TestSquirrelCageLimit : public QObject {
  Q_OBJECT
 private slots:
  void dolAgreesWithIndependentModel() {
    PlantParams p;
    p.R_c_Ohm = kInf;
    DolSettings s;
    s.duration_s = 1.0;
    s.output_interval_s = 1e-4;
    s.integrator.max_step_s = 10e-6;
    std::vector<DolSample> model;
    const auto res = run_dol(p, s, [&](const DolSample& x) { model.push_back(x); });
    QVERIFY(std::holds_alternative<DolSummary>(res));

    Reference r;
    r.Rs = p.R_s_Ohm;
    r.Rr = effective_rotor_resistance_Ohm(p);
    r.Lm = p.L_m_H;
    r.Ls = p.L_ls_H + p.L_m_H;
    r.Lr = p.L_lr_H + p.L_m_H;
    r.sigma = 1 - r.Lm * r.Lm / (r.Ls * r.Lr);
    r.p = p.pole_pairs;
    r.J = p.J_kg_m2;
    r.fp = p;
    const double Vpk = 230.0 * std::sqrt(2.0 / 3.0);
    RefState x{0.0, 0.0, 0.0, 0.0};
    const double h = 10e-6;
    double err_w = 0, err_T = 0, max_w = 0, max_T = 0;
    for (std::size_t k = 0; k < model.size(); ++k) {
      if (k > 0)
        for (int j = 0; j < 10; ++j) {
          const double t = (static_cast<double>(k - 1) * 10 + j) * h;
          const auto f = [&](double tt, const RefState& y) { return r.deriv(tt, y, Vpk, 50.0); };
          const RefState k1 = f(t, x), k2 = f(t + h / 2, x + (h / 2) * k1),
                         k3 = f(t + h / 2, x + (h / 2) * k2), k4 = f(t + h, x + h * k3);
          x = x + (h / 6) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
      err_w = std::max(err_w, std::abs(model[k].x.omega_r_rad_per_s - x.w));
      err_T = std::max(err_T, std::abs(model[k].T_e_N_m - r.torque(x)));
      max_w = std::max(max_w, std::abs(x.w));
      max_T = std::max(max_T, std::abs(r.torque(x)));
      // Same stator current, from the independent states.
      QVERIFY(std::abs(model[k].x.i.i_ds_A - x.i_s.real()) < 1e-6 * 60);
    }
    qInfo("max rel. speed error %.3g, torque error %.3g (of %.4g rad/s, %.4g N m)", err_w / max_w,
          err_T / max_T, max_w, max_T);
    QVERIFY(max_w > 150.0);  // the machine did run up
    QVERIFY(err_w / max_w < 1e-6);
    QVERIFY(err_T / max_T < 1e-6);
  }

  // The finite-Rc model approaches the Rc = inf one as 1/Rc: tenfold Rc, about tenfold closer.
  void finiteRcConvergesToTheLimit() {
    auto final_torque = [](double Rc) {
      PlantParams p;
      p.R_c_Ohm = Rc;
      DolSettings s;
      s.duration_s = 0.03;
      s.output_interval_s = 1e-3;
      // Stable explicit steps shrink with Rc (h < 2.8 / (Rc (1/Lm + 1/Lls + 1/Llr))).
      s.integrator.max_step_s = std::isfinite(Rc) ? 0.5 * max_stable_step_s(p, Method::rk4) : 5e-6;
      double T = 0;
      const auto res = run_dol(p, s, [&](const DolSample& x) { T = x.T_e_N_m; });
      return std::holds_alternative<DolSummary>(res) ? T : std::nan("");
    };
    const double T_inf = final_torque(kInf);
    const double d1 = std::abs(final_torque(2e3) - T_inf);
    const double d2 = std::abs(final_torque(2e4) - T_inf);
    qInfo("|T(Rc=2e3) - T(inf)| = %.4g N m, |T(Rc=2e4) - T(inf)| = %.4g N m, ratio %.2f", d1, d2, d1 / d2);
    QVERIFY(d1 > 1e-3);  // core loss does matter at Rc = 2 kOhm
    QVERIFY(d1 / d2 > 6.0 && d1 / d2 < 15.0);
  }
};

QTEST_APPLESS_MAIN(TestSquirrelCageLimit)
#include "test_squirrel_cage_limit.moc"
