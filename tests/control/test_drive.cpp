// control::Drive without a plant: its tick schedule (the position controller every N_pos ticks, the
// measured position read only then), the tick-boundary gain update through the mailbox, the
// heartbeat watchdog with its ramp and trip, the prefluxing command, and no allocation.
#include <QTest>
#include <cmath>

#include "control/drive.h"

#include "tests/support/counting_new.h"

using namespace smc::control;

namespace {

DriveConfig paper_config() {
  DriveConfig c;
  c.kind = ControllerKind::sgn;  // memoryless: i*_qse = -k sgn(s) shows each position tick's inputs
  c.reference.ref_kind = 2;      // a step of 1 rad
  c.reference.step_rad = 1;
  c.reference.step_t0_s = -1;  // already up at the first tick
  return c;
}

DriveSensors at_rest(real_t theta = 0) {
  return DriveSensors{0, 0, theta, 0, 300};
}

}  // namespace

class TestDrive : public QObject {
  Q_OBJECT
 private slots:
  void positionControllerRunsEveryNthTick() {
    Drive d;
    DriveConfig c = paper_config();
    c.drive.position_divider = 4;
    d.configure(c);
    QCOMPARE(d.position_divider(), 4u);
    QVERIFY(d.position_tick_due());
    d.tick(at_rest(0));  // theta 0 < 1 rad reference: s < 0, i* = +k
    QCOMPARE(d.position_out().i_qse_ref_A, c.gains.sgn_k_A);
    // Between position ticks the measured angle is not read: a wild value changes nothing.
    for (int k = 0; k < 3; ++k) {
      QVERIFY(!d.position_tick_due());
      d.tick(at_rest(5));
      QCOMPARE(d.position_out().i_qse_ref_A, c.gains.sgn_k_A);
      QCOMPARE(d.theta_meas_rad(), real_t(0));
    }
    QVERIFY(d.position_tick_due());
    d.tick(at_rest(5));  // now read: theta 5 > 1 rad, i* = -k
    QCOMPARE(d.position_out().i_qse_ref_A, -c.gains.sgn_k_A);
    QCOMPARE(d.theta_meas_rad(), real_t(5));
    QCOMPARE(d.ticks(), std::uint64_t{5});
  }

  // Identification and replay (issue 11): command_current() replaces the position controller from
  // the next position tick on, within the hard current limit; release and configure() undo it.
  void commandedCurrentReplacesTheController() {
    Drive d;
    DriveConfig c = paper_config();
    c.drive.position_divider = 2;
    c.limits.i_max_A = 10;  // with i*_dse = 8.8 A: |i*_qse| <= sqrt(100 - 77.44) = 4.75 A
    d.configure(c);
    d.command_current(real_t(1.25));
    d.tick(at_rest(0));  // the controller would give +k = 9 A
    QCOMPARE(d.position_out().i_qse_ref_A, real_t(1.25));
    QCOMPARE(d.position_out().s_rad_per_s, real_t(0));
    d.command_current(real_t(-7));
    d.tick(at_rest(0));  // not a position tick: the command holds
    QCOMPARE(d.position_out().i_qse_ref_A, real_t(1.25));
    d.tick(at_rest(0));
    QVERIFY(d.current_clamped());
    QCOMPARE(d.position_out().i_qse_ref_A,
             -std::sqrt(real_t(100) - c.drive.i_dse_ref_A * c.drive.i_dse_ref_A));
    d.release_current_command();
    d.tick(at_rest(0));
    d.tick(at_rest(0));
    QCOMPARE(d.position_out().i_qse_ref_A,
             std::sqrt(real_t(100) - c.drive.i_dse_ref_A * c.drive.i_dse_ref_A));
    d.command_current(real_t(2));
    d.configure(c);
    d.tick(at_rest(0));
    QVERIFY(d.position_out().i_qse_ref_A != real_t(2));
  }

  // The identification tests as a drive mode (ident_sequence.h): the schedule replaces the
  // position controller, within the hard limits, and says when it is over.
  void identificationTestsCommandTheCurrents() {
    Drive d;
    DriveConfig c = paper_config();
    c.drive.position_divider = 1;  // one position tick per tick: 10 kHz
    c.prefluxed = false;
    c.ident.test = static_cast<real_t>(IdentTest::dc);
    c.ident.dc_step_s = real_t(0.001);  // 10 ticks per level
    c.ident.dc_i2_A = 30;
    c.limits.i_max_A = 20;
    d.configure(c);
    QCOMPARE(ident_duration_s(c.ident), real_t(0.002));
    for (int k = 0; k < 25; ++k) {
      d.tick(at_rest(0));
      const real_t want = k < 10 ? c.ident.dc_i1_A : k < 20 ? real_t(20) : real_t(0);  // I2 clamped
      QCOMPARE(d.i_dse_ref_A(), want);
      QCOMPARE(d.position_out().i_qse_ref_A, real_t(0));
      QCOMPARE(d.ident_done(), k >= 20);
    }
    // no_load: below the speed reference the speed loop asks for positive torque current.
    c.ident.test = static_cast<real_t>(IdentTest::no_load);
    d.configure(c);
    for (int k = 0; k < 50; ++k) d.tick(at_rest(0));
    QVERIFY(d.position_out().i_qse_ref_A > 0);
    QCOMPARE(d.i_dse_ref_A(), c.drive.i_dse_ref_A);
    // coast: the torque step, then zero.
    c.ident.test = static_cast<real_t>(IdentTest::coast);
    c.ident.cd_accel_s = real_t(0.001);
    d.configure(c);
    d.tick(at_rest(0));
    QCOMPARE(d.position_out().i_qse_ref_A, c.ident.cd_i_A);
    for (int k = 0; k < 10; ++k) d.tick(at_rest(0));
    QCOMPARE(d.position_out().i_qse_ref_A, real_t(0));
    // Back to a normal run: the controller again.
    c.ident.test = 0;
    d.configure(c);
    d.tick(at_rest(0));
    QCOMPARE(d.position_out().i_qse_ref_A, c.gains.sgn_k_A);
    QVERIFY(!d.ident_done());
  }

  void measurementDelayLagsByWholePositionTicks() {
    Drive d;
    DriveConfig c = paper_config();
    c.drive.position_divider = 1;
    c.measurement_delay_ticks = 2;
    d.configure(c);
    const real_t theta[] = {1, 2, 3, 4, 5};
    real_t used[5];
    for (int k = 0; k < 5; ++k) {
      d.tick(at_rest(theta[k]));
      used[k] = d.theta_meas_rad();
    }
    QCOMPARE(used[0], real_t(0));  // the FIFO starts as the shaft at rest at the origin
    QCOMPARE(used[1], real_t(0));
    QCOMPARE(used[2], real_t(1));
    QCOMPARE(used[4], real_t(3));
  }

  void prefluxedStartAppliesTheResistiveDrop() {
    Drive d;
    DriveConfig c = paper_config();
    d.configure(c);
    QCOMPARE(d.command().d, c.drive.est_R_s_Ohm * c.drive.i_dse_ref_A);
    QCOMPARE(d.command().q, real_t(0));
    c.prefluxed = false;
    d.configure(c);
    QCOMPARE(d.command().d, real_t(0));
  }

  void gainsChangeOnlyAtAPositionTick() {
    Drive d;
    DriveConfig c = paper_config();
    c.drive.position_divider = 2;
    d.configure(c);
    d.tick(at_rest());
    ControllerGains g = c.gains;
    g.sgn_k_A = 3;
    QVERIFY(d.post_gains(g));
    g.sgn_k_A = 4;
    QVERIFY(!d.post_gains(g));  // the first set is not taken yet: nothing is overwritten
    d.tick(at_rest());          // not a position tick
    QCOMPARE(d.gains().sgn_k_A, c.gains.sgn_k_A);
    QCOMPARE(d.position_out().i_qse_ref_A, c.gains.sgn_k_A);
    d.tick(at_rest());  // the boundary: all gains of the post at once
    QCOMPARE(d.gains().sgn_k_A, real_t(3));
    QCOMPARE(d.position_out().i_qse_ref_A, real_t(3));
    QVERIFY(d.post_gains(g));  // the slot is free again
  }

  void watchdogRampsToZeroAndTrips() {
    Drive d;
    DriveConfig c = paper_config();
    c.drive.position_divider = 1;
    c.watchdog_ticks = 10;
    c.ramp_ticks = 4;
    d.configure(c);
    // Fed every 5 ticks: full torque for 100 ticks.
    for (int k = 0; k < 100; ++k) {
      if (k % 5 == 4) d.feed_watchdog();
      d.tick(at_rest());
      QCOMPARE(d.command_scale(), real_t(1));
    }
    QVERIFY(!d.ramping());
    // Silence: 10 more ticks at full scale, then 3/4, 2/4, 1/4, 0, then tripped.
    real_t scale[16];
    for (int k = 0; k < 16; ++k) {
      if (k == 12) d.feed_watchdog();  // too late: a ramp is never cancelled
      d.tick(at_rest());
      scale[k] = d.position_out().i_qse_ref_A / c.gains.sgn_k_A;
    }
    for (int k = 0; k < 10; ++k) QCOMPARE(scale[k], real_t(1));
    QCOMPARE(scale[10], real_t(0.75));
    QCOMPARE(scale[11], real_t(0.5));
    QCOMPARE(scale[12], real_t(0.25));
    QCOMPARE(scale[13], real_t(0));
    QVERIFY(d.tripped());
    // After the trip: no voltage at all.
    QCOMPARE(d.command().d, real_t(0));
    QCOMPARE(d.command().q, real_t(0));
    d.configure(c);  // a new run starts fed and untripped
    QVERIFY(!d.tripped());
    QCOMPARE(d.command_scale(), real_t(1));
  }

  void noWatchdogWhenOff() {
    Drive d;
    DriveConfig c = paper_config();
    d.configure(c);  // watchdog_ticks 0
    for (int k = 0; k < 100000; ++k) d.tick(at_rest());
    QVERIFY(!d.ramping());
    QCOMPARE(d.command_scale(), real_t(1));
  }

  void tickAllocatesNothing() {
    const long before = g_allocations.load();
    static Drive d;  // not on the heap, not in the count
    for (auto kind : kAllControllerKinds) {
      DriveConfig c = paper_config();
      c.kind = kind;
      c.watchdog_ticks = 100;
      d.configure(c);
      for (int k = 0; k < 20000; ++k) {
        if (k % 50 == 0) d.feed_watchdog();
        if (k % 777 == 0) d.post_gains(c.gains);
        d.tick(DriveSensors{real_t(0.1) * real_t(k % 13), real_t(-0.2), real_t(k) * real_t(1e-4), 1, 300});
      }
      QVERIFY(std::isfinite(d.command().d));
    }
    QCOMPARE(g_allocations.load() - before, 0L);
  }
};

QTEST_APPLESS_MAIN(TestDrive)
#include "test_drive.moc"
