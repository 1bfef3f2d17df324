// TargetSession in a processor-in-the-loop run and GET_STATS, against the fake backend (target_rig.h):
// each PIL_SENSORS is answered by one PIL_COMMAND echoing its step (at once, or from a later tick when
// the drive computes in an interrupt), no TELEMETRY, PIL_SENSORS outside a PIL run refused, a step
// while the previous one is computed refused, STOP ends the run, and STATS carries the backend's
// profile with the session's telemetry drop count.
#include "target_rig.h"

class TestTargetPil : public QObject {
  Q_OBJECT
 private slots:
  void eachStepIsAnsweredOnce() {
    Rig r;
    r.handshake();
    QVERIFY(r.start(1, 0, 0, RunMode::pil));
    QCOMPARE(r.session.mode(), RunMode::pil);
    for (std::uint32_t k = 0; k < 100; ++k) {
      r.send(PilSensors{k, 0, 0, static_cast<float>(k), 0, 300});
      PilCommand c;
      QVERIFY(r.sink.next(c));
      QCOMPARE(c.step, k);
      QCOMPARE(c.v_ds_V, 2.0f * static_cast<float>(k));
      QVERIFY(r.sink.frames.empty());
    }
    r.ticks(50);  // the clock does not tick a PIL run's drive, and sends no telemetry
    QCOMPARE(r.backend.ticks, 0L);
    QCOMPARE(r.sink.count(MsgType::telemetry), std::size_t{0});
    QCOMPARE(r.session.counters().pil_steps, std::uint64_t{100});
    r.send(Stop{});
    Status s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0});  // the run's end
    QCOMPARE(s.state, TargetState::idle);
    RunEnd e;  // a PIL run sends no telemetry: no samples to count
    QVERIFY(r.sink.next(e));
    QCOMPARE(e.samples, std::uint64_t{0});
    QCOMPARE(r.sink.status().answers, std::uint8_t{0x23});
  }

  void answerFromALaterTick() {
    Rig r;
    r.backend.pil_latency = 2;  // computed by the control interrupt two main-loop passes later
    r.handshake();
    QVERIFY(r.start(1, 0, 0, RunMode::pil));
    r.send(PilSensors{5, 0, 0, 1.5f, 0, 300});
    QVERIFY(r.sink.frames.empty());
    r.send(PilSensors{6, 0, 0, 1.5f, 0, 300});  // still computing the last one: refused
    QCOMPARE(r.sink.status().result, CommandResult::busy);
    r.ticks(1);
    QVERIFY(r.sink.frames.empty());
    r.ticks(1);
    PilCommand c;
    QVERIFY(r.sink.next(c));
    QCOMPARE(c.step, 5u);
    QCOMPARE(c.v_ds_V, 3.0f);
  }

  void sensorsOutsideAPilRunAreRefused() {
    Rig r;
    r.send(PilSensors{});
    QCOMPARE(r.sink.status().result, CommandResult::not_ready);
    r.handshake();
    r.send(PilSensors{});
    Status s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x24});
    QCOMPARE(s.result, CommandResult::busy);  // idle
    QVERIFY(r.start(1, 1));                   // an own-plant run
    r.send(PilSensors{});
    QCOMPARE(r.sink.status().result, CommandResult::busy);
  }

  void statsCarryTheProfile() {
    Rig r;
    r.handshake();
    TargetStats st;
    r.send(GetStats{});
    QVERIFY(r.sink.next(st));  // answered when idle too
    QCOMPARE(st.telemetry_dropped, 0u);
    QVERIFY(r.start(1, 1));
    r.sink.drop_telemetry = true;
    r.ticks(3);
    r.sink.frames.clear();
    r.send(GetStats{});
    QVERIFY(r.sink.next(st));
    QCOMPARE(st.clock_Hz, 1000u);
    QCOMPARE(st.control_ticks, std::uint64_t{3});
    QCOMPARE(st.telemetry_dropped, 3u);
  }
};

QTEST_APPLESS_MAIN(TestTargetPil)
#include "test_target_pil.moc"
