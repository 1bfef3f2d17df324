// The simulation's fast paths give the results of the plain ones: the quick plausibility check of
// the plant state against the full one, the exact stepper's complex form against the real 8x8
// exponential (and a diverged speed seen through it), the stepper with the caller's friction, and
// the metrics of a run with a bare MetricsSink (no samples built) against those of a run recording
// samples, and the reference samples shared between runs against the reference evaluated per tick.
#include <Eigen/Dense>
#include <QTest>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "control/drive.h"

#include "model/exp_stepper.h"
#include "model/experiments.h"
#include "model/plant_sim.h"
#include "model/runner.h"
#include "model/sinks.h"

using namespace smc::model;
using smc::control::ControllerKind;

namespace {
// [Phi | Gamma] at omega_re from the real 8x8 exponential, the stepper's definition.
Eigen::Matrix<double, 6, 8> real_exponential(const MachineConstants<double>& mc, double w, double h) {
  Eigen::Matrix<double, 8, 8> M = Eigen::Matrix<double, 8, 8>::Zero();
  for (int j = 0; j < 8; ++j) {
    MachineCurrents<double> e{};
    double* f[] = {&e.i_ds_A, &e.i_qs_A, &e.i_dr_A, &e.i_qr_A, &e.i_dm_A, &e.i_qm_A};
    double vd = 0, vq = 0;
    if (j < 6)
      *f[j] = 1.0;
    else
      (j == 6 ? vd : vq) = 1.0;
    const auto d = machine_derivative(mc, e, vd, vq, w);
    M.block<6, 1>(0, j) << d.i_ds_A, d.i_qs_A, d.i_dr_A, d.i_qr_A, d.i_dm_A, d.i_qm_A;
  }
  return (M * h).exp().topRows<6>();
}
}  // namespace

class TestFastPaths : public QObject {
  Q_OBJECT
 private slots:
  void implausibleStateCaughtInAnyVariable() {
    // The quick divergence check must see a NaN or an excess in every variable, not only the first.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int k = 0; k < 8; ++k) {
      for (const double bad : {nan, 1e30}) {
        PlantState<double> x{};
        double* vars[] = {&x.i.i_ds_A, &x.i.i_qs_A, &x.i.i_dr_A,          &x.i.i_qr_A,
                          &x.i.i_dm_A, &x.i.i_qm_A, &x.omega_r_rad_per_s, &x.theta_r_rad};
        QVERIFY(plant_state_plausible(x));
        *vars[k] = bad;
        QVERIFY2(!plant_state_plausible(x), qPrintable(QStringLiteral("variable %1 = %2").arg(k).arg(bad)));
        QVERIFY(check_plant_state(x, 0.0).has_value());
      }
    }
  }

  // Linear interpolation of the real [Phi | Gamma] between grid nodes, applied to a state: the
  // complex 3x4 form must give the same currents to rounding, on and between nodes.
  void complexFormMatchesRealExponential() {
    const PlantParams p;
    const auto mc = machine_constants<double>(p);
    const double h = 1e-4, dw = 0.25;
    ExpStepper st(p, h, dw);
    for (double w : {0.0, 0.1, 17.3, -42.6, 50.0, 50.1, -250.77}) {
      const double pos = w / dw;
      const double k = std::floor(pos), f = pos - k;
      const auto A = real_exponential(mc, k * dw, h), B = real_exponential(mc, (k + 1) * dw, h);
      Eigen::Matrix<double, 8, 1> x;
      x << 3.0, -2.0, -1.0, 1.5, 2.5, -0.7, 40.0, -25.0;
      const Eigen::Matrix<double, 6, 1> ya = A * x, yb = B * x;
      const Eigen::Matrix<double, 6, 1> ref = ya + f * (yb - ya);
      MachineCurrents<double> i{3.0, -2.0, -1.0, 1.5, 2.5, -0.7};
      st.step_electrical(i, w, 40.0, -25.0);
      const double got[] = {i.i_ds_A, i.i_qs_A, i.i_dr_A, i.i_qr_A, i.i_dm_A, i.i_qm_A};
      double e = 0;
      for (int r = 0; r < 6; ++r) e = std::max(e, std::abs(got[r] - ref[r]));
      qInfo("w_re %g: |complex - real| = %.3g A", w, e);
      QVERIFY(e < 1e-12);
    }
  }

  void divergedSpeedGivesNonFiniteCurrents() {
    const PlantParams p;
    ExpStepper st(p, 1e-4);
    MachineCurrents<double> i{1, 2, 3, 4, 5, 6};
    st.step_electrical(i, std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
    QVERIFY(!std::isfinite(i.i_ds_A) && !std::isfinite(i.i_qm_A));
  }

  // The step with the friction given by the caller is the step that computes it.
  void stepWithGivenFrictionIsTheSame() {
    const PlantParams p;
    const auto c = plant_constants<double>(p);
    ExpStepper st(p, 1e-4);
    PlantState<double> a;
    a.i = {4.0, 1.0, -3.5, -0.8, 0.5, 0.2};
    a.omega_r_rad_per_s = 0.3;
    PlantState<double> b = a;
    // The closed loop's form: the factors formed once, the torque carried from one step to the next
    // instead of formed again from the currents.
    PlantState<double> d = a;
    const ExpStepper::Factors f = st.factors(c);
    double Te = air_gap_torque_N_m(c.machine, d.i);
    for (int k = 0; k < 2000; ++k) {
      const PlantInput<double> u{30.0 * std::cos(1e-3 * k), 30.0 * std::sin(1e-3 * k), 0.2};
      st.step(a, c, u);
      st.step(b, c, u, friction_terms(p, b.omega_r_rad_per_s).total_N_m());
      st.step(d, c, f, u, friction_terms(p, d.omega_r_rad_per_s).total_N_m(), Te);
      QCOMPARE(Te, air_gap_torque_N_m(c.machine, d.i));
    }
    QVERIFY(std::memcmp(&a, &b, sizeof a) == 0);
    QVERIFY(std::memcmp(&a, &d, sizeof a) == 0);
    QVERIFY(std::abs(a.omega_r_rad_per_s - 0.3) > 0.1);  // it moved
  }

  // A run with only the metrics attached builds no samples; its metrics are the same bits.
  void metricsWithoutSamplesAreTheSame_data() {
    QTest::addColumn<int>("controller");
    QTest::addColumn<int>("condition");
    QTest::addRow("hosm nominal") << static_cast<int>(ControllerKind::hosm)
                                  << static_cast<int>(LoadCondition::nominal);
    QTest::addRow("sgn dc load") << static_cast<int>(ControllerKind::sgn)
                                 << static_cast<int>(LoadCondition::dc_load);
    QTest::addRow("ppi high inertia")
        << static_cast<int>(ControllerKind::ppi) << static_cast<int>(LoadCondition::high_inertia);
  }
  void metricsWithoutSamplesAreTheSame() {
    QFETCH(int, controller);
    QFETCH(int, condition);
    const Scenario s =
        paper_scenario(static_cast<ControllerKind>(controller), static_cast<LoadCondition>(condition));
    RecorderSink rec;
    const auto with_samples = run_scenario(s, &rec);
    const auto metrics_only = run_scenario(s);
    long counted = 0;  // the metrics skip the pre-roll (t < 0)
    for (const auto& x : rec.samples) counted += x.t_s >= 0.0 ? 1 : 0;
    QCOMPARE(counted, with_samples.metrics.samples);
    for (const auto& f : kMetricFields) {
      const double a = with_samples.metrics.*(f.field), b = metrics_only.metrics.*(f.field);
      QVERIFY2(std::memcmp(&a, &b, sizeof a) == 0, f.key);
    }
    QCOMPARE(metrics_only.metrics.samples, with_samples.metrics.samples);
    QCOMPARE(metrics_only.metrics.duration_s, with_samples.metrics.duration_s);
  }

  // A drive given its reference samples beforehand (DriveConfig::reference_samples, as the closed loop
  // shares them between runs) computes what a drive evaluating its reference every tick does, to the
  // bit, and past the given samples evaluates it again.
  void givenReferenceSamplesAreTheSame() {
    smc::control::DriveConfig plain =
        drive_config(paper_scenario(ControllerKind::hosm, LoadCondition::nominal), nullptr);
    plain.t_start_s = -0.0123;  // a pre-roll (a DC load's ramp): the samples' times include it
    std::vector<smc::control::ReferenceSample> given(600);
    smc::control::fill_reference_samples(plain, given.data(), static_cast<std::uint32_t>(given.size()));
    smc::control::DriveConfig shared = plain;
    shared.reference_samples = given.data();
    shared.reference_sample_count = static_cast<std::uint32_t>(given.size());
    smc::control::Drive a, b;
    a.configure(plain);
    b.configure(shared);
    for (int k = 0; k < 3000; ++k) {  // 1500 position ticks: past the 600 given
      const double t = 1e-4 * k;
      const smc::control::DriveSensors in{2.0 * std::cos(300 * t), 2.0 * std::sin(300 * t), 0.9 * t, 0.9,
                                          540.0};
      a.tick(in);
      b.tick(in);
      const auto ra = a.reference(), rb = b.reference();
      const auto ca = a.command(), cb = b.command();
      QVERIFY2(std::memcmp(&ra, &rb, sizeof ra) == 0 && ca.d == cb.d && ca.q == cb.q,
               qPrintable(QStringLiteral("tick %1").arg(k)));
    }
    QVERIFY(a.reference().theta_rad > 0.0);  // the cosine moved
  }

  // The closed loop keeps the reference samples per thread for the last few references: a run after
  // runs of other references and lengths on its thread gets the metrics of the same run on a new thread
  // (nothing kept), to the bit.
  void sharedReferenceIsTheRunsOwn() {
    Scenario a = paper_scenario(ControllerKind::hosm, LoadCondition::nominal);
    a.sim.duration_s = 0.4;
    Scenario b = a;
    b.reference.cos_A_rad = 1.0;
    b.sim.duration_s = 0.6;  // longer than a's samples
    Scenario c = b;
    c.gains.hosm_W = 12.0;  // another gain point on b's reference: shares b's samples
    const auto metrics_of = [](const Scenario& s) { return run_scenario(s).metrics; };
    metrics_of(a);
    const Metrics b_after_a = metrics_of(b), c_after_b = metrics_of(c);
    Metrics b_alone{}, c_alone{};
    std::thread([&] { b_alone = metrics_of(b); }).join();
    std::thread([&] { c_alone = metrics_of(c); }).join();
    for (const auto& f : kMetricFields) {
      QVERIFY2(std::memcmp(&(b_after_a.*f.field), &(b_alone.*f.field), sizeof(double)) == 0, f.key);
      QVERIFY2(std::memcmp(&(c_after_b.*f.field), &(c_alone.*f.field), sizeof(double)) == 0, f.key);
    }
    QVERIFY(b_after_a.theta_err_max_rad != c_after_b.theta_err_max_rad);  // the gains matter
  }
};

QTEST_APPLESS_MAIN(TestFastPaths)
#include "test_fast_paths.moc"
