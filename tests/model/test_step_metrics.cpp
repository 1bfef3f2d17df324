// Step-response metrics (model/metrics.h) on a known second-order response
//   y(t) = 1 - e^{-zeta wn t} (cos(wd t) + zeta / sqrt(1 - zeta^2) sin(wd t)),  wd = wn sqrt(1 - zeta^2)
// against its closed forms (overshoot e^{-pi zeta / sqrt(1 - zeta^2)}) and against the crossings found by
// bisection on the exact function (rise time, settling time); and the trapezoid, the NaN cases and the
// metrics of a closed-loop step run through run_scenario.
#include <QTest>
#include <cmath>
#include <functional>
#include <numbers>

#include "model/metrics.h"
#include "model/runner.h"
#include "model/sinks.h"

using namespace smc::model;
using smc::control::ReferenceKind;
using smc::control::ReferenceParams;

namespace {

double second_order(double zeta, double wn, double t) {
  if (t <= 0) return 0.0;
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  return 1 -
         std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t));
}

// The root of f in [a, b] (f(a), f(b) of opposite signs).
double bisect(const std::function<double(double)>& f, double a, double b) {
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    ((f(a) < 0) == (f(m) < 0) ? a : b) = m;
  }
  return 0.5 * (a + b);
}

ReferenceParams step_reference(double height, double t0) {
  ReferenceParams p;
  p.ref_kind = static_cast<double>(ReferenceKind::step);
  p.step_rad = height;
  p.step_t0_s = t0;
  return p;
}

// Feeds theta(t) = D y(t - t0) at fs over [0, T] (theta_err = theta - theta_ref, as a run's samples).
Metrics feed(const ReferenceParams& ref, const std::function<double(double)>& theta, double fs, double T) {
  MetricsSink m(0.8, 2e-3, step_move(ref));
  for (long k = 0; k <= static_cast<long>(T * fs); ++k) {
    const double t = static_cast<double>(k) / fs;
    const double th_ref = smc::control::reference_at(ref, nullptr, t).theta_rad;
    m.add(t, theta(t) - th_ref, 0.0, 0.0, 0.0, 0);
  }
  m.finish();
  return m.metrics();
}

}  // namespace

class TestStepMetrics : public QObject {
  Q_OBJECT
 private slots:
  void secondOrderStep_data() {
    QTest::addColumn<double>("zeta");
    QTest::addColumn<double>("height");
    QTest::newRow("zeta 0.3") << 0.3 << 2.0;
    QTest::newRow("zeta 0.6") << 0.6 << 1.0;
    QTest::newRow("zeta 0.9, negative") << 0.9 << -0.5;
  }
  void secondOrderStep() {
    QFETCH(double, zeta);
    QFETCH(double, height);
    const double wn = 40.0, t0 = 0.1, fs = 20000.0, T = 1.5;
    const auto y = [&](double t) { return second_order(zeta, wn, t - t0); };
    const Metrics m = feed(
        step_reference(height, t0), [&](double t) { return height * y(t); }, fs, T);
    // Overshoot: the closed form.
    const double os = 100 * std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta));
    QVERIFY2(std::abs(m.step_overshoot_pct - os) < 1e-3 * os + 1e-6,
             qPrintable(QString::number(m.step_overshoot_pct)));
    // Rise time: the exact 10 % and 90 % crossings (before the first peak, where y rises monotonically).
    const double t_peak = t0 + std::numbers::pi / (wn * std::sqrt(1 - zeta * zeta));
    const double t10 = bisect([&](double t) { return y(t) - 0.1; }, t0, t_peak);
    const double t90 = bisect([&](double t) { return y(t) - 0.9; }, t0, t_peak);
    QVERIFY2(std::abs(m.step_rise_time_s - (t90 - t10)) < 1e-6,
             qPrintable(QString::number(m.step_rise_time_s)));
    // Settling: the last time |y - 1| = 2 %, found on a fine grid then by bisection; the metric is the
    // first sample after it.
    double t_last = t0;
    for (double t = t0; t < T; t += 1e-5)
      if (std::abs(y(t) - 1) > kSettlingBand) t_last = t;
    const double exact =
        bisect([&](double t) { return std::abs(y(t) - 1) - kSettlingBand; }, t_last, t_last + 1e-5);
    QVERIFY2(
        m.step_settling_time_s >= exact - t0 - 1e-9 && m.step_settling_time_s <= exact - t0 + 1.0 / fs + 1e-9,
        qPrintable(QString("%1 vs %2").arg(m.step_settling_time_s).arg(exact - t0)));
    // 4 / (zeta wn), the envelope estimate, is the right order.
    QVERIFY(m.step_settling_time_s < 1.5 * 4 / (zeta * wn));
    // Steady state: the response has settled to well below a micro-radian.
    QVERIFY(std::abs(m.step_steady_error_rad) < 1e-6);
  }

  void steadyStateErrorIsTheTrailingMean() {
    // theta settles 0.05 rad short of the step, with a ripple of zero mean over the window.
    const auto ref = step_reference(1.0, 0.0);
    const Metrics m = feed(
        ref, [](double t) { return 0.95 + 0.01 * std::sin(2 * std::numbers::pi * 100 * t); }, 5000.0, 1.0);
    QVERIFY(std::abs(m.step_steady_error_rad + 0.05) < 1e-9);
    QVERIFY(std::isnan(m.step_settling_time_s));  // never within 2 % of the step
    QCOMPARE(m.step_overshoot_pct, 0.0);
  }

  void trapezoid() {
    // theta follows the trapezoid exactly, 5 ms late: the rise time is the reference's own, the
    // settling time 5 ms at most (the lag's tail).
    ReferenceParams p;
    p.ref_kind = static_cast<double>(ReferenceKind::trapezoid);
    p.trap_distance_rad = 4.0;
    p.trap_v_max_rad_per_s = 10.0;
    p.trap_a_max_rad_per_s2 = 50.0;
    const auto theta = [&](double t) { return smc::control::reference_at(p, nullptr, t - 0.005).theta_rad; };
    const Metrics m = feed(p, theta, 10000.0, 1.5);
    const auto ref = [&](double t) { return smc::control::reference_at(p, nullptr, t).theta_rad / 4.0; };
    const double end = smc::control::reference_motion_end_s(p, nullptr);
    const double rise = bisect([&](double t) { return ref(t) - 0.9; }, 0, end) -
                        bisect([&](double t) { return ref(t) - 0.1; }, 0, end);
    QVERIFY2(std::abs(m.step_rise_time_s - rise) < 1e-3, qPrintable(QString::number(m.step_rise_time_s)));
    QVERIFY(m.step_settling_time_s >= 0.0 && m.step_settling_time_s <= 0.005 + 1e-4);
    QCOMPARE(m.step_overshoot_pct, 0.0);
  }

  void notApplicable() {
    ReferenceParams cos1;  // the default reference: no step metrics
    QVERIFY(!step_move(cos1));
    QVERIFY(!step_move(step_reference(0.0, 0.0)));
    const Metrics m = feed(
        cos1, [](double) { return 0.0; }, 1000.0, 0.5);
    QVERIFY(std::isnan(m.step_rise_time_s) && std::isnan(m.step_overshoot_pct) &&
            std::isnan(m.step_settling_time_s) && std::isnan(m.step_steady_error_rad));
    // A run that ends before reaching 90 %: no rise time, no settling.
    const auto slow = feed(
        step_reference(1.0, 0.0), [](double t) { return 0.5 * t; }, 1000.0, 1.0);
    QVERIFY(std::isnan(slow.step_rise_time_s));
    QVERIFY(std::isnan(slow.step_settling_time_s));
  }

  void closedLoopStepRun() {
    // A 1 rad step for the PPI cascade: the metrics are those of the run's own samples.
    Scenario s = paper_scenario(smc::control::ControllerKind::ppi, LoadCondition::nominal);
    s.reference = step_reference(1.0, 0.05);
    s.sim.duration_s = 1.0;
    RecorderSink rec;
    const auto r = run_scenario(s, &rec);
    QVERIFY(!r.outcome.fault);
    const auto& m = r.metrics;
    QVERIFY(m.step_rise_time_s > 0 && m.step_rise_time_s < 0.95);
    QVERIFY(m.step_overshoot_pct >= 0);
    // Re-derive overshoot and the steady-state error from the recorded samples.
    double y_max = 0, e_sum = 0;
    int e_n = 0;
    const double t_last = rec.samples.back().t_s;
    for (const auto& x : rec.samples) {
      if (x.t_s >= 0.05) y_max = std::max(y_max, x.theta_ref_rad + x.theta_err_rad);
      if (x.t_s > t_last - kSteadyWindow_s + 1e-9) {
        e_sum += x.theta_err_rad;
        ++e_n;
      }
    }
    QVERIFY(std::abs(m.step_overshoot_pct - 100 * std::max(0.0, y_max - 1)) < 1e-9);
    QVERIFY2(std::abs(m.step_steady_error_rad - e_sum / e_n) < 1e-3 * std::abs(e_sum / e_n) + 1e-9,
             qPrintable(QString("%1 vs %2").arg(m.step_steady_error_rad).arg(e_sum / e_n)));
  }
};

QTEST_APPLESS_MAIN(TestStepMetrics)
#include "test_step_metrics.moc"
