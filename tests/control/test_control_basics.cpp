// Parameter-spec range checks and the Clarke/Park transforms of control/.
#include <QTest>
#include <cmath>
#include <limits>
#include <numbers>

#include "control/param_spec.h"
#include "control/transforms.h"

using namespace smc::control;

class TestControlBasics : public QObject {
  Q_OBJECT
 private slots:
  void rangeChecks() {
    const ParamSpec open_low{"x", "x", "Ohm", 1.0, 0.0, 10.0, false, true, false, ""};
    QCOMPARE(check_param(open_low, 0.0), ParamCheck::below_min);  // exclusive minimum
    QCOMPARE(check_param(open_low, 1e-9), ParamCheck::ok);
    QCOMPARE(check_param(open_low, 10.0), ParamCheck::ok);  // inclusive maximum
    QCOMPARE(check_param(open_low, 10.0001), ParamCheck::above_max);
    QCOMPARE(check_param(open_low, std::nan("")), ParamCheck::not_a_number);
    QCOMPARE(check_param(open_low, std::numeric_limits<double>::infinity()), ParamCheck::above_max);
    const ParamSpec unbounded{"Rc",  "Rc", "Ohm", 1.0, 0.0, std::numeric_limits<double>::infinity(),
                              false, true, false, ""};
    QCOMPARE(check_param(unbounded, std::numeric_limits<double>::infinity()), ParamCheck::ok);
    QCOMPARE(check_param(unbounded, -std::numeric_limits<double>::infinity()), ParamCheck::below_min);
    const ParamSpec whole{"p", "p", "-", 2.0, 1.0, 12.0, true, true, true, ""};
    QCOMPARE(check_param(whole, 2.5), ParamCheck::not_integer);
    QCOMPARE(check_param(whole, 1.0), ParamCheck::ok);
    char buf[64];
    QCOMPARE(QString(format_range(open_low, buf, sizeof buf)), QString("(0, 10] Ohm"));
    QCOMPARE(QString(format_range(unbounded, buf, sizeof buf)), QString("(0, inf] Ohm"));
  }

  void clarkeRoundTripAndAmplitudeInvariance() {
    // A balanced set of peak 5 A maps to a d-q vector of magnitude 5 A.
    for (double th = 0.0; th < 6.3; th += 0.37) {
      const ABC<double> abc{5 * std::cos(th), 5 * std::cos(th - 2 * std::numbers::pi / 3),
                            5 * std::cos(th + 2 * std::numbers::pi / 3)};
      const auto dq = clarke(abc);
      QVERIFY(std::abs(std::hypot(dq.d, dq.q) - 5.0) < 1e-12);
      QVERIFY(std::abs(std::atan2(dq.q, dq.d) - std::remainder(th, 2 * std::numbers::pi)) < 1e-12);
      const auto back = inverse_clarke(dq);
      QVERIFY(std::abs(back.a - abc.a) < 1e-12 && std::abs(back.b - abc.b) < 1e-12 &&
              std::abs(back.c - abc.c) < 1e-12);
    }
  }

  void parkAlignsWithRotatingVector() {
    const double th = 0.83;
    const DQ<double> x{std::cos(th) * 3.0, std::sin(th) * 3.0};
    const auto e = park(x, std::cos(th), std::sin(th));
    QVERIFY(std::abs(e.d - 3.0) < 1e-12 && std::abs(e.q) < 1e-12);
    const auto s = inverse_park(e, std::cos(th), std::sin(th));
    QVERIFY(std::abs(s.d - x.d) < 1e-12 && std::abs(s.q - x.q) < 1e-12);
  }
};

QTEST_APPLESS_MAIN(TestControlBasics)
#include "test_control_basics.moc"
