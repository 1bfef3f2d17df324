// The end of a run as the host counts it (protocol 3): RUN_END after the end STATUS with the run's
// first and last sample tick, samples and frames (also with frames the sink dropped, and for a run
// stopped before its first tick), RUN_END repeated after the next heartbeat echoes and no longer
// after a new START_RUN, a retried START_RUN answered with the run's first tick, and a truncated
// frame followed by heartbeats that does not trip the watchdog (the decoder's frame timeout).
#include "target_rig.h"

namespace {

// Pops frames up to and including the first RUN_END; false if there is none.
bool pop_run_end(LoopbackSink& sink, RunEnd& e) {
  while (!sink.frames.empty()) {
    const Captured c = sink.frames.front();
    sink.frames.pop_front();
    if (c.type == static_cast<std::uint8_t>(MsgType::run_end))
      return decode_message(Frame{c.type, c.payload}, e) == DecodeStatus::ok;
  }
  return false;
}

}  // namespace

class TestTargetRunEnd : public QObject {
  Q_OBJECT
 private slots:
  void runEndFollowsTheEndStatusWithTheCounts() {
    Rig r;
    r.handshake();
    r.ticks(7);
    r.backend.end_after = 50;
    QVERIFY(r.start(3, 4));
    r.ticks(60);
    // Samples at run ticks 0, 3, ..., 48 (17 of them, target ticks 7 .. 55), in 5 frames.
    Telemetry t;
    for (int k = 0; k < 5; ++k) QVERIFY(r.sink.next(t));
    const Status end = r.sink.status();
    QCOMPARE(end.answers, std::uint8_t{0});
    RunEnd e;
    QVERIFY(r.sink.next(e));
    QCOMPARE(e, (RunEnd{1, 7, 7 + 48, 3, 17, 5, TargetState::idle, FaultCode::none}));
    QVERIFY(r.sink.frames.empty());
    QCOMPARE(r.session.last_run_end(), e);
  }

  void droppedFramesAndFaultsAreInTheCounts() {
    Rig r;
    r.handshake();
    QVERIFY(r.start(1, 5));
    r.sink.drop_telemetry = true;  // the link's queue drops every frame: the host receives none
    r.ticks(12);
    r.backend.end_fault = FaultCode::overcurrent;
    r.backend.end_after = 13;
    r.ticks(1);
    RunEnd e;
    QVERIFY(pop_run_end(r.sink, e));
    QCOMPARE(e, (RunEnd{1, 0, 12, 1, 13, 3, TargetState::faulted, FaultCode::overcurrent}));
  }

  void stoppedBeforeItsFirstTick() {
    Rig r;
    r.handshake();
    r.ticks(3);
    QVERIFY(r.start(2, 0));
    r.send(Stop{});
    RunEnd e;
    QVERIFY(pop_run_end(r.sink, e));
    QCOMPARE(e, (RunEnd{1, 3, 3, 2, 0, 0, TargetState::idle, FaultCode::none}));
    QCOMPARE(r.sink.status().answers, std::uint8_t{0x23});  // STOP's answer comes after RUN_END
  }

  void runEndIsRepeatedAfterHeartbeatEchoesUntilTheNextRun() {
    Rig r;
    r.handshake();
    r.backend.end_after = 10;
    QVERIFY(r.start(1, 0));
    r.ticks(10);
    RunEnd first;
    QVERIFY(pop_run_end(r.sink, first));
    int repeats = 0;
    for (std::uint32_t k = 0; k < kRunEndRepeats + 5; ++k) {
      r.send(Heartbeat{k});
      Heartbeat hb;
      QVERIFY(r.sink.next(hb));  // the echo first: its round-trip time is not delayed
      QCOMPARE(hb.counter, k);
      RunEnd e;
      if (!r.sink.frames.empty()) {
        QVERIFY(r.sink.next(e));
        QCOMPARE(e, first);
        ++repeats;
      }
    }
    QCOMPARE(repeats, int{kRunEndRepeats});
    QCOMPARE(r.session.counters().run_end_repeats, std::uint64_t{kRunEndRepeats});

    // A new run ends the repeats of the old one at once.
    r.backend.end_after = 5;
    QVERIFY(r.start(1, 0));
    r.ticks(5);
    RunEnd second;
    QVERIFY(pop_run_end(r.sink, second));
    QCOMPARE(second.run, 2u);
    QVERIFY(r.start(1, 0));  // the third, running: no repeat of the second during it
    r.send(Heartbeat{99});
    Heartbeat hb;
    QVERIFY(r.sink.next(hb));
    QVERIFY(r.sink.frames.empty());
  }

  void retriedStartRunAnswersTheRunsFirstTick() {
    // The first answer lost, the host sends START_RUN again: busy, with the tick t = 0 is at.
    Rig r;
    r.handshake();
    r.ticks(11);
    QVERIFY(r.start(1, 4));
    r.ticks(30);
    r.sink.frames.clear();
    r.send(StartRun{1, 4, 0});
    const Status s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x22});
    QCOMPARE(s.result, CommandResult::busy);
    QCOMPARE(s.state, TargetState::running);
    QCOMPARE(s.tick, std::uint64_t{11});
  }

  void truncatedFrameFollowedByHeartbeatsDoesNotTripTheWatchdog() {
    // A valid header claiming 1024 bytes, cut short (a host reset, a lost USB packet), then normal
    // heartbeats every 20 ms. The decoder used to hold them back until 1034 bytes had arrived (74
    // heartbeats, 1.5 s): the watchdog (200 ms) faulted the run though they never stopped.
    Rig r;
    r.handshake();
    QVERIFY(r.start(1, 0));
    std::vector<std::uint8_t> big(kMaxFrameSize);
    big.resize(encode_frame(0x41, std::vector<std::uint8_t>(1024, 0x11), big));
    r.session.on_bytes(std::span(big).first(kHeaderSize), r.now_us);
    std::uint32_t hb = 0;
    for (int ms = 0; ms < 2000; ms += 20) {
      r.ticks(100);  // 20 ms at 5 kHz
      r.send(Heartbeat{hb++});
    }
    QCOMPARE(r.session.state(), TargetState::running);
    QCOMPARE(r.session.decoder_counters().timeouts, std::uint64_t{1});
    QCOMPARE(r.session.counters().watchdog_trips, std::uint64_t{0});
    std::size_t echoes = r.sink.count(MsgType::heartbeat);
    QCOMPARE(echoes, std::size_t{hb});  // every heartbeat answered
  }
};

QTEST_GUILESS_MAIN(TestTargetRunEnd)
#include "test_target_run_end.moc"
