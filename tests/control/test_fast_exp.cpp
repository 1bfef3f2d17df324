// control/fast_exp.h against libm (exp_inline within 1 ulp of std::exp, its special values; pow_positive
// against std::pow), and the drive's plain tick (Drive::tick<true>, the ideal installation's corrections
// left out) against the general one, bit for bit, tick after tick.
#include <QTest>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "control/drive.h"
#include "control/fast_exp.h"

using namespace smc::control;

namespace {

// The distance of b from a in units in the last place of a.
double ulps(double a, double b) {
  const double ulp = std::nextafter(std::abs(a), std::numeric_limits<double>::infinity()) - std::abs(a);
  return std::abs(a - b) / ulp;
}

DriveConfig hosm_config() {
  DriveConfig c;
  c.kind = ControllerKind::hosm;
  c.gains.hosm_rho = 0.3;  // the pow path
  c.reference.ref_kind = 0;
  return c;
}

}  // namespace

class TestFastExp : public QObject {
  Q_OBJECT
 private slots:
  void expWithinOneUlpOfLibm() {
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> wide(-699.0, 699.0), narrow(-10.0, 10.0), tiny(-1e-3, 1e-3);
    double worst = 0.0;
    for (int i = 0; i < 300000; ++i) {
      const double x = i % 3 == 0 ? wide(rng) : i % 3 == 1 ? narrow(rng) : tiny(rng);
      worst = std::max(worst, ulps(std::exp(x), exp_inline(x)));
    }
    QVERIFY2(worst <= 1.0, qPrintable(QString("worst %1 ulp").arg(worst)));
    // The grid's nodes and their neighbours: exact at 0, within an ulp elsewhere.
    QCOMPARE(exp_inline(0.0), 1.0);
    for (int j = -200; j <= 200; ++j) {
      const double x = j * std::log(2.0) / 64.0;
      QVERIFY(ulps(std::exp(x), exp_inline(x)) <= 1.0);
      QVERIFY(ulps(std::exp(std::nextafter(x, 1e9)), exp_inline(std::nextafter(x, 1e9))) <= 1.0);
    }
  }

  void expOutsideItsRangeIsLibms() {
    const double inf = std::numeric_limits<double>::infinity();
    QCOMPARE(exp_inline(-inf), 0.0);
    QCOMPARE(exp_inline(inf), inf);
    QVERIFY(std::isnan(exp_inline(std::numeric_limits<double>::quiet_NaN())));
    QCOMPARE(exp_inline(-745.5), std::exp(-745.5));  // underflow to zero
    QCOMPARE(exp_inline(-720.0), std::exp(-720.0));  // a subnormal result
    QCOMPARE(exp_inline(710.0), std::exp(710.0));    // overflow
  }

  void logWithinTwoToTheMinus52AbsoluteOfLibm() {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> lg(-300.0, 300.0), near1(0.5, 2.0);
    double worst = 0.0;
    for (int i = 0; i < 300000; ++i) {
      const double x = i % 2 ? std::pow(10.0, lg(rng)) : near1(rng);
      const double l = std::log(x);
      // Absolute near log x = 0, else relative (a few ulp of log x).
      worst = std::max(worst, std::abs(log_inline(x) - l) / std::max(1.0, std::abs(l)));
    }
    QVERIFY2(worst < 4 * 0x1p-52, qPrintable(QString("worst %1").arg(worst)));
    QCOMPARE(log_inline(0.0), -std::numeric_limits<double>::infinity());
    QVERIFY(std::isnan(log_inline(-1.0)));
    QCOMPARE(log_inline(1e-310), std::log(1e-310));  // subnormal: libm's
  }

  void powPositiveAgreesWithPow() {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> lg(-12.0, 4.0), y(0.05, 1.0);
    double worst = 0.0;
    for (int i = 0; i < 100000; ++i) {
      const double x = std::pow(10.0, lg(rng)), e = y(rng);
      worst = std::max(worst, std::abs(pow_positive(x, e) / std::pow(x, e) - 1.0));
    }
    QVERIFY2(worst < 1e-14, qPrintable(QString("worst relative %1").arg(worst)));
    QCOMPARE(pow_positive(0.0, 0.3), 0.0);
  }

  // The plain tick must give the general tick's numbers exactly: a drive of each, the same readings.
  void plainTickEqualsGeneralTick() {
    Drive plain, general;
    const DriveConfig c = hosm_config();
    plain.configure(c);
    general.configure(c);
    QVERIFY(plain.plain());
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < 2000; ++k) {
      const DriveSensors in{5 * u(rng), 5 * u(rng), 0.3 * u(rng), 10 * u(rng), 300};
      plain.tick<true>(in);
      general.tick<false>(in);
      QCOMPARE(plain.command().d, general.command().d);
      QCOMPARE(plain.command().q, general.command().q);
      QCOMPARE(plain.position_out().i_qse_ref_A, general.position_out().i_qse_ref_A);
      QCOMPARE(plain.current_loop().v_dse_V, general.current_loop().v_dse_V);
    }
  }

  // Any correction makes the drive not plain (then only the general tick is used).
  void correctionsAreNotPlain() {
    Drive d;
    DriveConfig c = hosm_config();
    c.drive.i_offset_a_A = 0.1;
    d.configure(c);
    QVERIFY(!d.plain());
    c = hosm_config();
    c.drive.i_offset_b_A = -0.0;  // x - (-0) is not x for x = -0
    d.configure(c);
    QVERIFY(!d.plain());
    c = hosm_config();
    c.drive.encoder_direction = -1;
    d.configure(c);
    QVERIFY(!d.plain());
    c = hosm_config();
    c.drive.phase_order = 1;
    d.configure(c);
    QVERIFY(!d.plain());
  }
};

QTEST_APPLESS_MAIN(TestFastExp)
#include "test_fast_exp.moc"
