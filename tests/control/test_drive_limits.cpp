// control::Drive's hard limits (drive_limits.h): gains that demand more than the limit are clamped
// in the output path, a measured quantity beyond its limit trips the drive, and the trip latches
// (zero voltage) until the next configure(). Infinite limits (the default) change nothing.
#include <QTest>
#include <cmath>

#include "control/drive.h"

using namespace smc::control;

namespace {

DriveConfig sgn_config() {
  DriveConfig c;
  c.kind = ControllerKind::sgn;  // i*_qse = +-k: the demand is exactly the gain
  c.reference.ref_kind = 2;      // a step of 1 rad, already up
  c.reference.step_rad = 1;
  c.reference.step_t0_s = -1;
  c.drive.position_divider = 1;
  return c;
}

DriveSensors sensors(real_t i_ds_A = 0, real_t theta_rad = 0, real_t omega_rad_per_s = 0) {
  return DriveSensors{i_ds_A, 0, theta_rad, omega_rad_per_s, 300};
}

real_t magnitude(real_t a, real_t b) {
  return std::sqrt(a * a + b * b);
}

}  // namespace

class TestDriveLimits : public QObject {
  Q_OBJECT
 private slots:
  void checkLimitsNamesTheBadField() {
    DriveLimits l;
    l.i_max_A = 10;
    l.i_trip_A = 12;
    QCOMPARE(std::string(check_limits(l)), std::string());
    l.i_trip_A = 5;
    QVERIFY(std::string(check_limits(l)).find("i_trip_A") != std::string::npos);
    l.i_trip_A = 12;
    l.v_max_V = std::nan("");
    QVERIFY(std::string(check_limits(l)).find("v_max_V") != std::string::npos);
    l.v_max_V = 100;
    l.theta_min_rad = 1;
    l.theta_max_rad = 1;
    QVERIFY(std::string(check_limits(l)).find("theta_min_rad") != std::string::npos);
  }

  void gainsDemandingMoreThanTheLimitAreClamped() {
    Drive d;
    DriveConfig c = sgn_config();
    c.gains.sgn_k_A = 100;      // the link's gain table allows this ...
    c.gains.i_q_limit_A = 100;  // ... and this
    c.limits.i_max_A = 10;      // the target's hard limit does not
    c.limits.v_max_V = 20;
    d.configure(c);
    const real_t i_d = d.i_dse_ref_A();
    QCOMPARE(i_d, c.drive.i_dse_ref_A);  // 8.8 A < 10 A: unchanged
    real_t i_q_max = 0, v_max = 0;
    for (int k = 0; k < 2000; ++k) {
      const real_t theta = k % 2 == 0 ? real_t(0) : real_t(2);  // s flips sign: +-k demanded
      d.tick(sensors(0, theta));
      i_q_max = std::max(i_q_max, std::abs(d.position_out().i_qse_ref_A));
      v_max = std::max(v_max, magnitude(d.command().d, d.command().q));
      QVERIFY(d.current_clamped());
    }
    QVERIFY(magnitude(i_d, i_q_max) <= real_t(10) * (1 + 1e-12));
    QVERIFY(std::abs(magnitude(i_d, i_q_max) - real_t(10)) < 1e-9);  // at the limit, not below it
    QVERIFY(v_max <= real_t(20) * (1 + 1e-12));
    QVERIFY(d.voltage_clamped());
    QVERIFY(!d.tripped());

    // The flux current alone above the limit: cut to it, nothing left for torque.
    c.drive.i_dse_ref_A = 30;
    d.configure(c);
    QCOMPARE(d.i_dse_ref_A(), real_t(10));
    d.tick(sensors());
    QCOMPARE(d.position_out().i_qse_ref_A, real_t(0));
  }

  void measuredOvercurrentTripsAndLatches() {
    Drive d;
    DriveConfig c = sgn_config();
    c.limits.i_max_A = 10;
    c.limits.i_trip_A = 12;
    d.configure(c);
    for (int k = 0; k < 10; ++k) d.tick(sensors(real_t(11.9)));
    QVERIFY(!d.tripped());
    d.tick(sensors(real_t(12.5)));
    QVERIFY(d.tripped());
    QCOMPARE(d.trip(), DriveTrip::overcurrent);
    QCOMPARE(d.command().d, real_t(0));
    QCOMPARE(d.command().q, real_t(0));
    // Latched: normal readings do not bring the output back.
    for (int k = 0; k < 1000; ++k) {
      d.tick(sensors());
      QCOMPARE(d.command().d, real_t(0));
      QCOMPARE(d.command().q, real_t(0));
      QCOMPARE(d.trip(), DriveTrip::overcurrent);
    }
    d.configure(c);  // only a new run clears it
    QVERIFY(!d.tripped());
    d.tick(sensors());
    QVERIFY(d.command().d != real_t(0) || d.command().q != real_t(0));
  }

  void overspeedTravelAndRunLengthTrip() {
    DriveConfig c = sgn_config();
    c.limits.omega_max_rad_per_s = 50;
    c.limits.theta_min_rad = -1;
    c.limits.theta_max_rad = 3;
    c.limits.max_run_ticks = 100;
    Drive d;
    d.configure(c);
    d.tick(sensors(0, 0, -51));
    QCOMPARE(d.trip(), DriveTrip::overspeed);
    d.configure(c);
    d.tick(sensors(0, real_t(3.01)));
    QCOMPARE(d.trip(), DriveTrip::travel_limit);
    d.configure(c);
    d.tick(sensors(0, real_t(-1.01)));
    QCOMPARE(d.trip(), DriveTrip::travel_limit);
    d.configure(c);
    for (int k = 0; k < 100; ++k) d.tick(sensors(0, real_t(0.5), real_t(10)));
    QVERIFY(!d.tripped());
    d.tick(sensors(0, real_t(0.5)));  // the 101st position tick
    QCOMPARE(d.trip(), DriveTrip::run_length);
    QCOMPARE(d.command().q, real_t(0));
  }

  void infiniteLimitsChangeNothing() {
    // The same run with the default (infinite) limits and with limits far away: bit-identical.
    DriveConfig c = sgn_config();
    Drive a, b;
    a.configure(c);
    c.limits.i_max_A = 1e6;
    c.limits.i_trip_A = 1e6;
    c.limits.v_max_V = 1e6;
    b.configure(c);
    for (int k = 0; k < 5000; ++k) {
      const auto s = sensors(real_t(0.001) * real_t(k % 17), real_t(k % 3), real_t(1));
      a.tick(s);
      b.tick(s);
      QCOMPARE(a.command().d, b.command().d);
      QCOMPARE(a.command().q, b.command().q);
    }
  }
};

QTEST_APPLESS_MAIN(TestDriveLimits)
#include "test_drive_limits.moc"
