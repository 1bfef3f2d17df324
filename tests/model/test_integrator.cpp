// Test 5: the integrators' measured order of convergence, and the RK4 stability limit that the
// core-loss mode imposes (spec section 1), found from the eigenvalues of the electrical Jacobian.
#include <Eigen/Dense>
#include <QTest>
#include <cmath>

#include "model/experiments.h"

using namespace smc::model;

namespace {

// Final state of a direct-on-line start (continuous supply, mechanics coupled) with a given step.
PlantState<double> dol_final_state(Method m, double h, double T_s) {
  PlantParams p;
  DolSettings s;
  s.duration_s = T_s;
  s.output_interval_s = T_s;
  s.integrator = {m, h};
  PlantState<double> x;
  const auto res = run_dol(p, s, [&](const DolSample& y) { x = y.x; });
  return std::holds_alternative<DolSummary>(res) ? x : PlantState<double>{};
}

double max_current_difference(const PlantState<double>& x, const PlantState<double>& y) {
  const auto& a = x.i;
  const auto& b = y.i;
  return std::max({std::abs(a.i_ds_A - b.i_ds_A), std::abs(a.i_qs_A - b.i_qs_A),
                   std::abs(a.i_dr_A - b.i_dr_A), std::abs(a.i_qr_A - b.i_qr_A),
                   std::abs(a.i_dm_A - b.i_dm_A), std::abs(a.i_qm_A - b.i_qm_A)});
}

// Jacobian of the (linear) electrical subsystem at a given speed, by finite differences of the model.
Eigen::Matrix<double, 6, 6> electrical_jacobian(const PlantParams& p, double omega_r) {
  const auto c = machine_constants<double>(p);
  Eigen::Matrix<double, 6, 6> A;
  auto to_vec = [](const MachineCurrents<double>& m) {
    Eigen::Matrix<double, 6, 1> v;
    v << m.i_ds_A, m.i_qs_A, m.i_dr_A, m.i_qr_A, m.i_dm_A, m.i_qm_A;
    return v;
  };
  for (int j = 0; j < 6; ++j) {
    MachineCurrents<double> e;
    double* fields[] = {&e.i_ds_A, &e.i_qs_A, &e.i_dr_A, &e.i_qr_A, &e.i_dm_A, &e.i_qm_A};
    *fields[j] = 1.0;  // the system is linear in the currents at fixed speed: exact columns
    A.col(j) = to_vec(machine_derivative(c, e, 0.0, 0.0, c.pole_pairs * omega_r));
  }
  return A;
}

}  // namespace

class TestIntegrator : public QObject {
  Q_OBJECT
 private slots:
  void measuredOrder_data() {
    QTest::addColumn<int>("method");
    QTest::addColumn<double>("order");
    QTest::addRow("rk4") << static_cast<int>(Method::rk4) << 4.0;
    QTest::addRow("heun") << static_cast<int>(Method::heun) << 2.0;
  }
  void measuredOrder() {
    QFETCH(int, method);
    QFETCH(double, order);
    const auto m = static_cast<Method>(method);
    // 0.1 s of a DOL start: a large, nonlinear transient. Reference: RK4 at 0.25 us.
    const double T = 0.1;
    const PlantState<double> ref = dol_final_state(Method::rk4, 0.25e-6, T);
    const double h0 = m == Method::rk4 ? 8e-6 : 4e-6;
    const double e1 = max_current_difference(dol_final_state(m, h0, T), ref);
    const double e2 = max_current_difference(dol_final_state(m, h0 / 2, T), ref);
    const double e3 = max_current_difference(dol_final_state(m, h0 / 4, T), ref);
    const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e3);
    qInfo("errors %.3g, %.3g, %.3g A: observed orders %.2f, %.2f", e1, e2, e3, p1, p2);
    // Within half an order: at 8 us the stiff mode has |h lambda| ~ 1 and RK4 is slightly pre-asymptotic.
    QVERIFY(std::abs(p1 - order) < 0.5);
    QVERIFY(std::abs(p2 - order) < 0.5);
  }

  void stabilityLimitOfTheCoreLossMode() {
    const PlantParams p;
    double lam_max = 0;
    for (double w : {0.0, 50.0, 157.0, -157.0}) {
      Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> es(electrical_jacobian(p, w));
      for (int k = 0; k < 6; ++k) {
        QVERIFY(es.eigenvalues()[k].real() < 0);  // the electrical subsystem is stable
        lam_max = std::max(lam_max, std::abs(es.eigenvalues()[k]));
      }
    }
    const double h_rk4 = kRk4StabilityBound / lam_max;
    qInfo("stiffest mode |lambda| = %.4g 1/s, RK4 limit %.3g us, estimate %.4g 1/s", lam_max, h_rk4 * 1e6,
          stiff_mode_magnitude_per_s(p));
    QVERIFY(std::abs(lam_max - 1.33e5) < 0.02 * 1.33e5);
    QVERIFY(std::abs(h_rk4 - 21e-6) < 1e-6);
    QVERIFY(std::abs(stiff_mode_magnitude_per_s(p) - lam_max) < 0.02 * lam_max);
    QVERIFY(IntegratorSettings{}.max_step_s < h_rk4);  // the default respects it
    QVERIFY(DolSettings{}.integrator.max_step_s < h_rk4);
  }

  void rk4StableJustBelowTheLimitAndNotAbove() {
    const PlantParams p;
    const double h_lim = max_stable_step_s(p, Method::rk4);
    for (const double factor : {0.9, 1.1}) {
      DolSettings s;
      s.duration_s = 0.2;
      s.output_interval_s = 1e-3;
      s.integrator.max_step_s = factor * h_lim;
      const auto res = run_dol(p, s, {});
      QCOMPARE(std::holds_alternative<DolSummary>(res), factor < 1.0);
    }
  }
};

QTEST_APPLESS_MAIN(TestIntegrator)
#include "test_integrator.moc"
