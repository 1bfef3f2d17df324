// Sensor models: encoder quantisation, differenced speed, the speed filter's step response, and the
// current ADC (offset, rounding, clamp), each against hand-computed values.
#include <QTest>
#include <cmath>
#include <numbers>

#include "model/sensors.h"

using namespace smc::model;

namespace {
SensorParams encoder(double lines, double f_c_Hz = 0.0) {
  SensorParams p;
  p.encoder_lines = lines;
  p.speed_filter_Hz = f_c_Hz;
  return p;
}
}  // namespace

class TestSensors : public QObject {
  Q_OBJECT
 private slots:
  void tableDefaultsAreIdeal() {
    const auto d = defaults_from(sensor_param_table());
    QCOMPARE(d.encoder_lines, 0.0);
    QCOMPARE(d.adc_bits, 0.0);
    QCOMPARE(d.current_full_scale_A, 50.0);
    QVERIFY(validate_sensors(d).empty());
    SensorParams p;
    QVERIFY(set_param(sensor_param_table(), p, "encoder_lines", 1024.5).has_value());
    QVERIFY(set_param(sensor_param_table(), p, "adc_bits", 25).has_value());
    QVERIFY(set_param(sensor_param_table(), p, "current_full_scale_A", 0.0).has_value());
    QVERIFY(!set_param(sensor_param_table(), p, "adc_bits", 12).has_value());
  }

  void idealEncoderPassesThrough() {
    Encoder enc(SensorParams{});
    for (int k = 0; k < 10; ++k) {
      const auto s = enc.sample(0.3 * k - 1.0, 2.0 * k, 1e-4);
      QCOMPARE(s.theta_meas_rad, 0.3 * k - 1.0);
      QCOMPARE(s.omega_meas_rad_per_s, 2.0 * k);
    }
  }

  void positionQuantisation() {
    const double q = 2 * std::numbers::pi / 4000.0;  // 1000 lines, quadrature
    Encoder enc(encoder(1000));
    QCOMPARE(enc.count_rad(), q);
    // Hand values: floor counts towards -inf, so -0.5 q reads -q and 2.5 q reads 2 q.
    QVERIFY(std::abs(enc.sample(-0.5 * q, 0, 1e-4).theta_meas_rad + q) < 1e-15);
    QVERIFY(std::abs(enc.sample(2.5 * q, 0, 1e-4).theta_meas_rad - 2 * q) < 1e-15);
    for (double th = -7.0; th < 7.0; th += 0.01237) {
      const double m = enc.sample(th, 0.0, 1e-4).theta_meas_rad;
      QVERIFY(th - m >= 0.0 && th - m < q * (1 + 1e-9));  // error within one count
      const double counts = m / q;
      QVERIFY(std::abs(counts - std::round(counts)) < 1e-6);  // a whole number of counts
    }
  }

  void speedFromConstantSpeed() {
    // theta = omega t at 10 rad/s, Ts = 200 us: 1.27 counts per sample, so each differenced estimate
    // is off by less than one count per sample, q/Ts = 7.85 rad/s, and their mean over N samples
    // by less than q/(N Ts), because the counts telescope.
    const double q = 2 * std::numbers::pi / 4000.0, Ts = 200e-6;
    for (const double omega : {10.0, -10.0}) {
      for (const double f_c : {0.0, 50.0}) {
        Encoder enc(encoder(1000, f_c));
        const int N = 2000;
        double sum = 0.0;
        enc.sample(0.013, omega, Ts);  // first sample: no history
        for (int k = 1; k <= N; ++k) {
          const auto s = enc.sample(0.013 + omega * k * Ts, omega, Ts);
          if (f_c == 0.0 || k > 200)  // 200 samples = 12.6 time constants of the 50 Hz filter
            QVERIFY(std::abs(s.omega_meas_rad_per_s - omega) < q / Ts);
          sum += s.omega_meas_rad_per_s;
        }
        if (f_c == 0.0) QVERIFY(std::abs(sum / N - omega) <= q / (N * Ts) * (1 + 1e-9));
      }
    }
  }

  void filterStepResponseAtOneTimeConstant() {
    // f_c chosen so tau = 1/(2 pi f_c) = 100 samples of 100 us. The shaft starts turning at 10 rad/s
    // at sample 0; the raw estimate steps to 10 rad/s from sample 1, so after tau (sample 100) the
    // output is 10 (1 - 1/e) = 6.3212 rad/s. A 1e6-line encoder keeps quantisation far below 1 %.
    const double Ts = 100e-6, tau = 100 * Ts, omega = 10.0;
    Encoder enc(encoder(1e6, 1.0 / (2 * std::numbers::pi * tau)));
    double y = 0.0;
    for (int k = 0; k <= 100; ++k) y = enc.sample(omega * k * Ts, omega, Ts).omega_meas_rad_per_s;
    const double expected = omega * (1.0 - std::exp(-1.0));
    QVERIFY2(std::abs(y - expected) < 0.01 * expected, qPrintable(QString::number(y)));
    // reset() forgets the history and the filter state.
    enc.reset();
    QCOMPARE(enc.sample(5.0, omega, Ts).omega_meas_rad_per_s, 0.0);
    // With an ideal encoder the same filter acts on the true speed.
    SensorParams ideal = encoder(0, 1.0 / (2 * std::numbers::pi * tau));
    Encoder lag(ideal);
    for (int k = 1; k <= 100; ++k) y = lag.sample(0.0, omega, Ts).omega_meas_rad_per_s;
    QVERIFY(std::abs(y - expected) < 1e-9);
  }

  void currentSensor() {
    SensorParams p;
    p.current_offset_A = 0.1;
    QCOMPARE(measure_current_A(p, 1.234), 1.334);  // ideal ADC: offset only
    QCOMPARE(measure_current_A(p, 60.0), 60.1);    // and no clamp
    p.adc_bits = 12;                               // step = 100 A / 4096 = 0.0244140625 A
    QCOMPARE(current_step_A(p), 0.0244140625);
    // 1.1 A / step = 45.056 -> 45 counts = 1.0986328125 A; -2.0 + 0.1 = -1.9 A -> -77.824 -> -78.
    QCOMPARE(measure_current_A(p, 1.0), 1.0986328125);
    QCOMPARE(measure_current_A(p, -2.0), -78 * 0.0244140625);
    QCOMPARE(measure_current_A(p, 60.0), 50.0);
    QCOMPARE(measure_current_A(p, -60.0), -50.0);
    p.current_offset_A = 0.0;
    for (double i = -49.9; i < 49.9; i += 0.377)
      QVERIFY(std::abs(measure_current_A(p, i) - i) <= 0.5 * 0.0244140625 + 1e-12);
  }

  // The current sensors' white noise: off by default, the configured SD, zero mean, uncorrelated
  // from sample to sample, and the same sequence again for the same seed (another for another).
  void currentNoiseIsWhiteGaussianAndRepeatable() {
    SensorParams p;
    QVERIFY(!CurrentNoise(p).active());
    p.current_noise_A = 0.05;
    CurrentNoise a(p), b(p);
    QVERIFY(a.active());
    const int n = 40000;
    double sum = 0, sum2 = 0, lag1 = 0, prev = 0;
    for (int k = 0; k < n; ++k) {
      const double x = a.next_A();
      QCOMPARE(b.next_A(), x);  // same seed, same noise
      sum += x;
      sum2 += x * x;
      lag1 += x * prev;
      prev = x;
    }
    const double sd = std::sqrt(sum2 / n);
    // 40000 samples: the SD's estimate is within 1 % (3.5 standard errors), the mean within 4 sd/sqrt(n).
    QVERIFY2(std::abs(sd / 0.05 - 1) < 0.0125, qPrintable(QString::number(sd)));
    QVERIFY2(std::abs(sum / n) < 4 * 0.05 / std::sqrt(n), qPrintable(QString::number(sum / n)));
    QVERIFY2(std::abs(lag1 / sum2) < 4 / std::sqrt(n), qPrintable(QString::number(lag1 / sum2)));
    p.noise_seed = 2;
    CurrentNoise c(p);
    SensorParams q = p;
    q.noise_seed = 1;
    CurrentNoise d(q);
    QVERIFY(c.next_A() != d.next_A());
  }
};

QTEST_APPLESS_MAIN(TestSensors)
#include "test_sensors.moc"
