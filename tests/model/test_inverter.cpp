// Inverter models: average-model voltage limit, PWM period averages against the reference, the
// sinusoidal/space-vector linear ranges, a hand-built SVPWM sequence and the dead-time voltage error.
#include <QTest>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "model/inverter.h"

using namespace smc::model;
using smc::control::ABC;
using smc::control::DQ;

namespace {
constexpr double kVdc = 300.0;
constexpr double kT = 100e-6;  // 10 kHz
const double kSqrt3 = std::sqrt(3.0);

InverterParams pwm_params(Modulation m, double dead_time_s) {
  InverterParams p;
  p.mode = 1.0;
  p.modulation = static_cast<double>(static_cast<int>(m));
  p.V_dc_V = kVdc;
  p.f_pwm_Hz = 1.0 / kT;
  p.dead_time_s = dead_time_s;
  return p;
}

DQ<double> polar(double mag, double angle) {
  return {mag * std::cos(angle), mag * std::sin(angle)};
}

// Segments must tile [0, T] in order: durations positive, last end exactly T, at most 7.
bool tiles_period(const PwmPeriod& pp) {
  if (pp.count == 0 || pp.count > kMaxPwmSegments) return false;
  double t0 = 0.0, sum = 0.0;
  for (const auto& s : pp.used()) {
    if (!(s.t_end_s > t0)) return false;
    sum += s.t_end_s - t0;
    t0 = s.t_end_s;
  }
  return std::abs(sum - kT) < 1e-15 && pp.used().back().t_end_s == pp.period_s;
}
}  // namespace

class TestInverter : public QObject {
  Q_OBJECT
 private slots:
  void tableAndValidation() {
    const auto d = defaults_from(inverter_param_table());
    const InverterParams s;
    QCOMPARE(d.V_dc_V, 300.0);
    QCOMPARE(d.dead_time_s, s.dead_time_s);
    QCOMPARE(d.f_pwm_Hz, 10000.0);
    QVERIFY(validate_inverter(s).empty());
    InverterParams p;
    QVERIFY(set_param(inverter_param_table(), p, "mode", 0.5).has_value());  // integer field
    QVERIFY(set_param(inverter_param_table(), p, "dead_time_s", 60e-6).has_value());
    QVERIFY(!set_param(inverter_param_table(), p, "f_pwm_Hz", 1e6).has_value());
    QCOMPARE(validate_inverter(p).size(), std::size_t{1});  // 2 us dead time >= T/2 = 0.5 us
  }

  void averageModelLimit() {
    const double limit = kVdc / kSqrt3;  // 173.205 V
    const auto inside = average_inverter({100.0, -120.0}, kVdc);
    QCOMPARE(inside.v_V.d, 100.0);
    QCOMPARE(inside.v_V.q, -120.0);
    QVERIFY(!inside.saturated);
    // Just inside (the limit itself) is untouched; just beyond is already scaled back to it.
    QVERIFY(!average_inverter(polar(limit, 0.4), kVdc).saturated);
    const auto beyond = average_inverter(polar(limit * (1 + 1e-6), 0.4), kVdc);
    QVERIFY(beyond.saturated && std::abs(std::hypot(beyond.v_V.d, beyond.v_V.q) - limit) < 1e-9);
    for (double angle = -3.0; angle < 3.2; angle += 0.7) {
      const auto out = average_inverter(polar(400.0, angle), kVdc);
      QVERIFY(out.saturated);
      QVERIFY(std::abs(std::hypot(out.v_V.d, out.v_V.q) - limit) < 1e-9);
      QVERIFY(std::abs(out.v_V.d - limit * std::cos(angle)) < 1e-9);
      QVERIFY(std::abs(out.v_V.q - limit * std::sin(angle)) < 1e-9);
    }
  }

  void pwmAverageEqualsReferenceInLinearRange() {
    for (const auto m : {Modulation::sinusoidal, Modulation::space_vector}) {
      const auto p = pwm_params(m, 0.0);
      const double limit = m == Modulation::sinusoidal ? kVdc / 2.0 : kVdc / kSqrt3;
      for (const double frac : {0.0, 0.1, 0.5, 0.9, 1.0}) {
        for (double angle = 0.0; angle < 2 * std::numbers::pi; angle += 0.13) {
          const auto ref = polar(frac * limit, angle);
          const auto pp = pwm_period(p, ref, {1.0, -1.0, 0.5});
          QVERIFY(tiles_period(pp));
          QVERIFY(!pp.saturated);
          const auto avg = period_average(pp);
          QVERIFY2(std::abs(avg.d - ref.d) < 1e-9 && std::abs(avg.q - ref.q) < 1e-9,
                   qPrintable(QString("m=%1 |v|=%2 angle=%3").arg(int(m)).arg(frac * limit).arg(angle)));
        }
      }
    }
  }

  void sinusoidalSaturatesBeforeSpaceVector() {
    // 165 V on the a axis: v_a = 165 > Vdc/2, v_b = v_c = -82.5. Sinusoidal: d_a = 0.5 + 0.55 -> 1,
    // d_b = d_c = 0.5 - 0.275 = 0.225, so v_ds = (2/3) Vdc (1 - 0.225) = 155 V, v_qs = 0.
    const DQ<double> ref{165.0, 0.0};
    const auto sin_pp = pwm_period(pwm_params(Modulation::sinusoidal, 0.0), ref, {0, 0, 0});
    QVERIFY(sin_pp.saturated);
    const auto sin_avg = period_average(sin_pp);
    QVERIFY(std::abs(sin_avg.d - 155.0) < 1e-9 && std::abs(sin_avg.q) < 1e-9);
    const auto sv_pp = pwm_period(pwm_params(Modulation::space_vector, 0.0), ref, {0, 0, 0});
    QVERIFY(!sv_pp.saturated);
    const auto sv_avg = period_average(sv_pp);
    QVERIFY(std::abs(sv_avg.d - 165.0) < 1e-9 && std::abs(sv_avg.q) < 1e-9);
    // Vdc/sqrt(3) is the hexagon's inscribed circle, touched at 30 deg (between two active vectors):
    // there v_a - v_c = sqrt(3)|v| exceeds Vdc just beyond 173.2 V. At 0 deg the hexagon reaches
    // (2/3) Vdc = 200 V, so 180 V still fits there (v_a + v0 = 135 V, d_a = 0.95).
    const auto sv = pwm_params(Modulation::space_vector, 0.0);
    QVERIFY(pwm_period(sv, polar(175.0, std::numbers::pi / 6), {0, 0, 0}).saturated);
    QVERIFY(!pwm_period(sv, polar(173.0, std::numbers::pi / 6), {0, 0, 0}).saturated);
    QVERIFY(!pwm_period(sv, {180.0, 0.0}, {0, 0, 0}).saturated);
    QVERIFY(pwm_period(sv, {201.0, 0.0}, {0, 0, 0}).saturated);
  }

  void spaceVectorSequenceByHand() {
    // v = (100, 0): v_a = 100, v_b = v_c = -50; v0 = -(100 - 50)/2 = -25, so d_a = 0.5 + 75/300 = 0.75
    // and d_b = d_c = 0.25. Leg a is high over [T/8, 7T/8], b and c over [3T/8, 5T/8]. With only a
    // high, v_aN = (2/3) Vdc and v_ds = (2/3) Vdc = 200 V; with none or all high, zero.
    const auto pp = pwm_period(pwm_params(Modulation::space_vector, 0.0), {100.0, 0.0}, {0, 0, 0});
    QCOMPARE(pp.count, std::size_t{5});
    const double ends[5] = {kT / 8, 3 * kT / 8, 5 * kT / 8, 7 * kT / 8, kT};
    const double vd[5] = {0.0, 200.0, 0.0, 200.0, 0.0};
    for (std::size_t k = 0; k < 5; ++k) {
      QVERIFY(std::abs(pp.segments[k].t_end_s - ends[k]) < 1e-15);
      QVERIFY(std::abs(pp.segments[k].v_ds_V - vd[k]) < 1e-9);
      QVERIFY(std::abs(pp.segments[k].v_qs_V) < 1e-9);
    }
    QVERIFY(std::abs(pp.duty[0] - 0.75) < 1e-15 && std::abs(pp.duty[1] - 0.25) < 1e-15);
  }

  void deadTimeVoltageError() {
    // Clarke d removes the common mode, so v_ds = (2/3) Vdc (S_a - S_b/2 - S_c/2) and
    // v_qs = Vdc (S_b - S_c)/sqrt(3), S_x being each leg's average high time / T. Dead time changes
    // S_x by -td/T for i_x > 0 (rising edge late) and +td/T for i_x < 0 (falling edge late).
    const double td = 2e-6;
    const double e = kVdc * td / kT;  // 6 V
    const DQ<double> ref{50.0, 30.0};
    struct Case {
      ABC<double> i;
      double dvd, dvq;
    };
    const Case cases[] = {
        {{5.0, 0.0, 0.0}, -(2.0 / 3.0) * e, 0.0},          // only a: S_a - td/T
        {{-5.0, 0.0, 0.0}, +(2.0 / 3.0) * e, 0.0},         // only a, negative: S_a + td/T
        {{5.0, -2.0, -3.0}, -(4.0 / 3.0) * e, 0.0},        // a out, b and c in: (-1 - 1/2 - 1/2)(2/3)e
        {{0.0, 4.0, 0.0}, +(1.0 / 3.0) * e, -e / kSqrt3},  // only b: (2/3)(-1/2)(-e), (-e)/sqrt(3)
    };
    for (const auto m : {Modulation::sinusoidal, Modulation::space_vector}) {
      for (const auto& c : cases) {
        const auto pp = pwm_period(pwm_params(m, td), ref, c.i);
        QVERIFY(tiles_period(pp));
        const auto avg = period_average(pp);
        QVERIFY2(std::abs(avg.d - (ref.d + c.dvd)) < 1e-9 && std::abs(avg.q - (ref.q + c.dvq)) < 1e-9,
                 qPrintable(QString("avg (%1, %2)").arg(avg.d).arg(avg.q)));
      }
    }
  }

  // The period-average model (mode pwm-average) is the switching model's period average: with a
  // sign (i_td = 0) for any currents, and with a band for currents beyond it; inside the band the
  // drop is proportional to the current; the clamps at the pulse limits are the same. Within t_d f_pwm
  // of duty from a clamp the period average fades the drop out (next test), so it is compared there
  // only for continuity.
  void periodAverageModelIsTheSwitchingModelsMean() {
    const ABC<double> currents[] = {
        {5.0, 0.0, 0.0}, {-5.0, 0.0, 0.0}, {5.0, -2.0, -3.0}, {0.0, 4.0, -4.0}, {1.5, -1.2, -0.3}};
    const DQ<double> refs[] = {{50.0, 30.0}, {-120.0, 80.0}, {165.0, 0.0}, {-147.0, 0.0}, {0.0, 0.0}};
    for (const auto m : {Modulation::sinusoidal, Modulation::space_vector})
      for (const double band : {0.0, 0.25})
        for (const auto& ref : refs)
          for (const auto& i : currents) {
            InverterParams p = pwm_params(m, 2e-6);
            p.mode = 2.0;
            p.dead_time_band_A = band;
            const auto pp = pwm_period(p, ref, i);
            const double loss = p.dead_time_s * p.f_pwm_Hz;
            if (std::any_of(pp.duty.begin(), pp.duty.end(),
                            [&](double d) { return (d > 0 && d < loss) || (d < 1 && d > 1 - loss); }))
              continue;
            const auto want = period_average(pp);
            const auto got = pwm_average_inverter(p, ref, i);
            QVERIFY2(std::abs(got.v_V.d - want.d) < 1e-9 && std::abs(got.v_V.q - want.q) < 1e-9,
                     qPrintable(QString("ref (%1, %2): (%3, %4) against (%5, %6)")
                                    .arg(ref.d)
                                    .arg(ref.q)
                                    .arg(got.v_V.d)
                                    .arg(got.v_V.q)
                                    .arg(want.d)
                                    .arg(want.q)));
            QCOMPARE(got.saturated, pp.saturated);
          }
    // Inside the band: phase a alone at 0.1 A with i_td = 0.2 A loses half of the full drop.
    InverterParams p = pwm_params(Modulation::space_vector, 2e-6);
    p.dead_time_band_A = 0.2;
    const double e = kVdc * 2e-6 / kT;
    const auto half = pwm_average_inverter(p, {50.0, 30.0}, {0.1, 0.0, 0.0});
    QVERIFY(std::abs(half.v_V.d - (50.0 - 0.5 * (2.0 / 3.0) * e)) < 1e-9 &&
            std::abs(half.v_V.q - 30.0) < 1e-9);
  }

  // The period average is continuous in the reference through the clamp at the pulse limits (the
  // switching model loses the whole dead-time drop at d = 1: V_dc t_d f_pwm = 6 V at once, which an
  // output-error fit's finite differences turned into derivatives that swamped every other).
  void periodAverageIsContinuousThroughTheClamp() {
    for (const auto m : {Modulation::sinusoidal, Modulation::space_vector})
      for (const double i_a : {-1.0, 1.0}) {
        InverterParams p = pwm_params(m, 2e-6);
        p.dead_time_band_A = 0.2;
        const double step = 1e-3;
        double worst = 0;
        auto prev = pwm_average_inverter(p, {140.0, 0.0}, {i_a, -0.5 * i_a, -0.5 * i_a}).v_V;
        for (double v = 140.0 + step; v < 180.0; v += step) {
          const auto now = pwm_average_inverter(p, {v, 0.0}, {i_a, -0.5 * i_a, -0.5 * i_a}).v_V;
          worst = std::max(worst, std::abs(now.d - prev.d) + std::abs(now.q - prev.q));
          prev = now;
        }
        // The slope is at most 2 V/V (where the drop fades out) around the clamp: no jump.
        QVERIFY2(worst < 2.5 * step, qPrintable(QString::number(worst)));
      }
  }

  void deadTimeClampsAtPulseLimits() {
    // Sinusoidal, v = (-147, 0): d_a = 0.5 - 0.49 = 0.01 (a 1 us pulse, shorter than td = 2 us),
    // d_b = d_c = 0.5 + 73.5/300 = 0.745. Without dead time v_ds = (2/3)300(0.01 - 0.745) = -147 V;
    // with i_a > 0 the a pulse vanishes: v_ds = 200 (0 - 0.745) = -149 V.
    const auto p = pwm_params(Modulation::sinusoidal, 2e-6);
    const auto avg = period_average(pwm_period(p, {-147.0, 0.0}, {1.0, 0.0, 0.0}));
    QVERIFY(std::abs(avg.d + 149.0) < 1e-9 && std::abs(avg.q) < 1e-9);
    // A leg clamped at d = 1 never switches, so a negative current cannot lengthen it: the result is
    // the saturated 155 V of the sinusoidal case above, unchanged by dead time on leg a.
    for (const double i_a : {-1.0, 1.0}) {
      const auto sat = period_average(pwm_period(p, {165.0, 0.0}, {i_a, 0.0, 0.0}));
      QVERIFY(std::abs(sat.d - 155.0) < 1e-9);
      // Likewise at d = 0: v = (-165, 0) gives d_a = 0, d_b = d_c = 0.775, v_ds = 200 (0 - 0.775).
      const auto off = period_average(pwm_period(p, {-165.0, 0.0}, {i_a, 0.0, 0.0}));
      QVERIFY(std::abs(off.d + 155.0) < 1e-9);
    }
    // Falling edge late near d -> 1 is clamped to the period end: the segments still tile [0, T].
    for (double v = 140.0; v < 150.0; v += 0.5)
      QVERIFY(tiles_period(pwm_period(p, {v, 0.0}, {-1.0, 1.0, -1.0})));
  }
};

QTEST_APPLESS_MAIN(TestInverter)
#include "test_inverter.moc"
