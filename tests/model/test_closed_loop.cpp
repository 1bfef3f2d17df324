// The closed loop: field orientation, the paper's qualitative results, accuracy of the default
// integration against RK4 at 1 us, and a failing load reported plainly.
#include <QTest>
#include <cmath>

#include "control/vector_control.h"
#include "model/exp_stepper.h"
#include "model/runner.h"
#include "model/sinks.h"

using namespace smc::model;
using smc::control::ControllerKind;

namespace {
Metrics run_metrics(ControllerKind c, LoadCondition cond, double rho = 0.5, double lambda = 0.1) {
  Scenario s = paper_scenario(c, cond);
  s.gains.hosm_rho = rho;
  s.gains.hosm_lambda = lambda;
  const auto r = run_scenario(s);
  return r.metrics;
}
}  // namespace

class TestClosedLoop : public QObject {
  Q_OBJECT
 private slots:
  // Vector control + plant at a held speed, with a constant torque-current command: at steady state
  // Te = Kt i*_qse (Kt from the controller's model, which ignores Rc) and |psi_r| = Lm i*_dse.
  void fieldOrientation_data() {
    QTest::addColumn<double>("speed");
    QTest::addColumn<double>("iq");
    for (double w : {0.0, 20.0, 60.0})
      for (double iq : {-3.0, 3.0, 6.0}) QTest::addRow("w=%g iq=%g", w, iq) << w << iq;
  }
  void fieldOrientation() {
    QFETCH(double, speed);
    QFETCH(double, iq);
    const PlantParams p;
    smc::control::DriveParams d;  // estimates = the plant's values, no Rc
    const auto g = smc::control::derive_current_loop(d);
    smc::control::VectorControlState vs;
    const double Tc = 1e-4;
    ExpStepper stepper(p, Tc);
    const auto pc = plant_constants<double>(p, 0.0, /*lock_speed=*/true);
    PlantState<double> x;
    x.omega_r_rad_per_s = speed;
    smc::control::DQ<double> pending{0, 0};
    double Te_sum = 0, psi_sum = 0;
    int n = 0;
    for (int k = 0; k < 10000; ++k) {  // 1 s: many rotor time constants
      const auto out =
          smc::control::vector_control_step(g, vs, {x.i.i_ds_A, x.i.i_qs_A, speed, 8.8, iq, 300.0}, Tc);
      const PlantInput<double> u{pending.d, pending.q, 0.0};
      pending = {out.v_ds_ref_V, out.v_qs_ref_V};
      stepper.step(x, pc, u);
      if (k >= 8000) {
        Te_sum += air_gap_torque_N_m(pc.machine, x.i);
        psi_sum += std::hypot(p.L_lr_H * x.i.i_dr_A + p.L_m_H * x.i.i_dm_A,
                              p.L_lr_H * x.i.i_qr_A + p.L_m_H * x.i.i_qm_A);
        ++n;
      }
    }
    const double Lr = p.L_lr_H + p.L_m_H;
    const double Kt = 1.5 * p.pole_pairs * p.L_m_H * p.L_m_H / Lr * 8.8;
    const double Te = Te_sum / n, psi = psi_sum / n;
    qInfo("w %g, i*q %g: Te %.4g vs Kt i* %.4g N m (Kt %.4g), |psi_r| %.4g vs %.4g Wb", speed, iq, Te,
          Kt * iq, Kt, psi, p.L_m_H * 8.8);
    QVERIFY(std::abs(Te - Kt * iq) <= 0.03 * std::abs(Kt * iq));
    QVERIFY(std::abs(psi - p.L_m_H * 8.8) <= 0.03 * p.L_m_H * 8.8);
  }

  void ppiErrorIsPeakSpeedOverKpp() {
    const auto m = run_metrics(ControllerKind::ppi, LoadCondition::nominal);
    const double expected = 2.5 * 2 * 3.141592653589793 / 1.3 / 100.0;  // omega_pk / KPP
    QVERIFY2(std::abs(m.theta_err_max_rad - expected) < 0.1 * expected,
             qPrintable(QString::number(m.theta_err_max_rad)));
  }

  void slidingModeBeatsPpi_data() {
    QTest::addColumn<int>("condition");
    QTest::addRow("nominal") << static_cast<int>(LoadCondition::nominal);
    QTest::addRow("high inertia") << static_cast<int>(LoadCondition::high_inertia);
  }
  void slidingModeBeatsPpi() {
    QFETCH(int, condition);
    const auto cond = static_cast<LoadCondition>(condition);
    const double ppi = run_metrics(ControllerKind::ppi, cond).theta_err_max_rad;
    for (auto c : {ControllerKind::hosm, ControllerKind::sgn, ControllerKind::slotine}) {
      const double e = run_metrics(c, cond).theta_err_max_rad;
      qInfo("%s: max |theta_err| %.4g rad vs PPI %.4g rad", smc::control::controller_name(c), e, ppi);
      QVERIFY(e < 0.75 * ppi);  // "well below": the paper reports a factor 2.4-5
    }
  }

  void signumChattersSuperTwistingDoesNot() {
    const auto sgn = run_metrics(ControllerKind::sgn, LoadCondition::nominal);
    const auto hosm = run_metrics(ControllerKind::hosm, LoadCondition::nominal);
    qInfo("chattering TV: sgn %.4g, hosm %.4g A/s (ratio %.0f); RMS: sgn %.3g, hosm %.3g A",
          sgn.chattering_tv_A_per_s, hosm.chattering_tv_A_per_s,
          sgn.chattering_tv_A_per_s / hosm.chattering_tv_A_per_s, sgn.chattering_rms_A,
          hosm.chattering_rms_A);
    QVERIFY(sgn.chattering_tv_A_per_s >= 100.0 * hosm.chattering_tv_A_per_s);
    // No chattering: the deviation from a 2 ms moving mean is a small fraction of the signal.
    QVERIFY(hosm.chattering_rms_A < 0.03 * hosm.i_qse_ref_max_A);
    QVERIFY(sgn.chattering_rms_A > 0.5 * sgn.i_qse_ref_max_A);
  }

  // Fig. 11: tracking degrades as rho falls below 0.5. In this model that shows with a lambda
  // large enough for the |s|^rho term to matter (lambda = 1); at the paper's lambda = 0.1 the
  // integral term dominates and rho changes max |theta_err| by less than a quarter.
  void lowerRhoDegradesTracking() {
    const double e5 = run_metrics(ControllerKind::hosm, LoadCondition::nominal, 0.5, 1.0).theta_err_max_rad;
    const double e3 = run_metrics(ControllerKind::hosm, LoadCondition::nominal, 0.3, 1.0).theta_err_max_rad;
    const double e1 = run_metrics(ControllerKind::hosm, LoadCondition::nominal, 0.1, 1.0).theta_err_max_rad;
    qInfo("lambda 1: max |theta_err| rho 0.5 %.4g, 0.3 %.4g, 0.1 %.4g rad", e5, e3, e1);
    QVERIFY(e3 > 1.5 * e5);
    QVERIFY(e1 > 1.5 * e3);
    const double p5 = run_metrics(ControllerKind::hosm, LoadCondition::nominal, 0.5).theta_err_max_rad;
    const double p2 = run_metrics(ControllerKind::hosm, LoadCondition::nominal, 0.2).theta_err_max_rad;
    qInfo("lambda 0.1: rho 0.5 %.4g, rho 0.2 %.4g rad", p5, p2);
    QVERIFY(std::abs(p2 - p5) < 0.25 * p5);
  }

  void defaultIntegrationMatchesRk4At1us() {
    Scenario fast = paper_scenario();
    Scenario ref = fast;
    ref.sim.integration = static_cast<double>(PlantIntegration::rk4);
    ref.sim.rk4_step_s = 1e-6;
    RecorderSink a, b;
    run_scenario(fast, &a);
    run_scenario(ref, &b);
    QCOMPARE(a.samples.size(), b.samples.size());
    double err = 0;
    for (std::size_t k = 0; k < a.samples.size(); ++k)
      err = std::max(err, std::abs(a.samples[k].theta_true_rad - b.samples[k].theta_true_rad));
    qInfo("max |theta(default) - theta(RK4 1 us)| = %.3g rad over %zu samples", err, a.samples.size());
    // The figure README "Performance" states; a factor of 3 either way fails (another machine's libm
    // moves it by far less).
    constexpr double kReadmeFigure_rad = 5.76e-7;
    QVERIFY2(err > kReadmeFigure_rad / 3 && err < 3 * kReadmeFigure_rad, qPrintable(QString::number(err)));
  }

  void exactStepperIsExactAtFixedSpeed() {
    // On a grid node the stepper is the matrix exponential: compare with RK4 at 10 ns.
    const PlantParams p;
    const double h = 1e-4;
    ExpStepper st(p, h, 0.25);
    const auto c = machine_constants<double>(p);
    for (double w_re : {0.0, 50.0, 50.1}) {  // 50.1 lies between nodes: interpolated
      MachineCurrents<double> x{3.0, -2.0, -1.0, 1.5, 2.5, -0.7};
      MachineCurrents<double> y = x;
      st.step_electrical(x, w_re, 40.0, -25.0);
      PlantState<double> z;
      z.i = y;
      const auto f = [&](double, const PlantState<double>& q) {
        PlantState<double> d;
        d.i = machine_derivative(c, q.i, 40.0, -25.0, w_re);
        return d;
      };
      for (int k = 0; k < 10000; ++k) z = rk4_step(f, 0.0, z, h / 10000);
      const double e = std::max({std::abs(x.i_ds_A - z.i.i_ds_A), std::abs(x.i_qr_A - z.i.i_qr_A),
                                 std::abs(x.i_dm_A - z.i.i_dm_A)});
      qInfo("w_re %g: |exp - rk4| = %.3g A", w_re, e);
      QVERIFY(e < (w_re == 50.1 ? 1e-6 : 1e-10));
    }
  }

  void fullDcLoadFailsVisibly() {
    Scenario s = paper_scenario(ControllerKind::hosm, LoadCondition::dc_load);
    s.load.T0_N_m = kRatedTorque_N_m;
    const auto r = run_scenario(s);
    qInfo("%s", r.verdict.c_str());
    QVERIFY(r.verdict.find("tracking lost") != std::string::npos);
    // ... while the default 25 % load is held.
    const auto ok = run_scenario(paper_scenario(ControllerKind::hosm, LoadCondition::dc_load));
    QVERIFY(ok.verdict.empty());
  }

  // Defect 8: a reference that overflows (a table built past the file reader's bounds) gave NaN in
  // every row and a "completed" run with contradictory metrics. Now the first non-finite reference
  // ends the run "diverged", naming it, and no non-finite value reaches a sink.
  void nonFiniteReferenceDiverges_data() {
    QTest::addColumn<bool>("metrics_only");
    QTest::newRow("every field") << false;
    QTest::newRow("metrics only") << true;
  }
  void nonFiniteReferenceDiverges() {
    QFETCH(bool, metrics_only);
    Scenario s = paper_scenario();
    s.reference.ref_kind = static_cast<double>(smc::control::ReferenceKind::table);
    OwnedReferenceTable tb;
    tb.t = {0.0, 0.5, 1.0};
    tb.theta = {0.0, 1e308, -1e308};  // the Hermite interpolant of the second interval overflows
    tb.omega = {0.0, 0.0, 0.0};
    tb.alpha = {0.0, 0.0, 0.0};
    s.reference_table = tb;
    RecorderSink rec;
    const auto r = run_scenario(s, metrics_only ? nullptr : &rec);
    qInfo("%s", r.verdict.c_str());
    QCOMPARE(static_cast<int>(r.outcome.end), static_cast<int>(RunOutcome::End::diverged));
    QVERIFY(r.outcome.fault);
    // Named: the reference, or what overflowed from it first (the sliding variable s).
    QVERIFY2(QByteArray("theta_ref omega_ref theta_err omega_err s i_qse_ref")
                 .split(' ')
                 .contains(QByteArray(r.outcome.fault->variable.c_str())),
             r.outcome.fault->variable.c_str());
    QVERIFY(r.outcome.fault->t_s > 0.0 && r.outcome.fault->t_s <= 0.5 + 1e-3);
    QVERIFY(r.verdict.find("diverged") != std::string::npos);
    for (const auto& smp : rec.samples)
      for (const auto& c : kSampleColumns) QVERIFY2(std::isfinite(smp.*c.field), c.name);
    QVERIFY(std::isfinite(r.metrics.theta_err_max_rad));
  }

  void stopRequestEndsTheRun() {
    Scenario s = paper_scenario();
    std::atomic<bool> stop{true};
    RecorderSink rec;
    ClosedLoop loop(s);
    const auto out = loop.run(rec, &stop);
    QCOMPARE(static_cast<int>(out.end), static_cast<int>(RunOutcome::End::stopped));
    QVERIFY(rec.samples.size() <= 2);
  }
};

QTEST_APPLESS_MAIN(TestClosedLoop)
#include "test_closed_loop.moc"
