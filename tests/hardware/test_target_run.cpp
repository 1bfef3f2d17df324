// TargetSession runs against a fake backend (target_rig.h): telemetry numbering, batch sizes and the
// end of a run, duration, STOP, dropped frames, the watchdog ramp and fault, backend faults, unknown
// and malformed frames, the link going away, and zero heap allocations over a long run.
#include "control/controller_params.h"
#include "target_rig.h"
#include "tests/support/counting_new.h"

class TestTargetRun : public QObject {
  Q_OBJECT
 private slots:
  void runTelemetryNumbering() {
    Rig r;
    r.handshake();
    r.ticks(7);  // idle ticks count too: the tick counter is the target's clock
    QCOMPARE(r.session.tick(), std::uint64_t{7});
    r.backend.end_after = 50;  // the backend completes on its 50th tick
    QVERIFY(r.start(3, 4));
    QCOMPARE(r.session.samples_per_frame(), 4u);
    r.ticks(60);
    // Samples at run ticks 0, 3, ..., 48 (17): four frames of 4 and the partial one of 1.
    std::vector<std::uint32_t> seq;
    std::vector<float> n;
    Telemetry t;
    for (std::uint32_t k = 0; k < 5; ++k) {
      QVERIFY(r.sink.next(t));
      seq.push_back(t.sequence);
      QCOMPARE(t.tick, std::uint64_t{7 + 12ull * k});
      QCOMPARE(t.decimation, std::uint16_t{3});
      QCOMPARE(t.channel_count, std::uint8_t{3});
      QCOMPARE(t.sample_count, static_cast<std::uint8_t>(k < 4 ? 4 : 1));
      for (std::size_t i = 0; i < t.sample_count; ++i) n.push_back(t.value(i, 0));
    }
    QCOMPARE(seq, (std::vector<std::uint32_t>{0, 1, 2, 3, 4}));
    QCOMPARE(n.size(), std::size_t{17});
    for (std::size_t i = 0; i < n.size(); ++i) QCOMPARE(n[i], static_cast<float>(3 * i));
    const Status end = r.sink.status();  // unsolicited, after the last TELEMETRY
    QCOMPARE(end.answers, std::uint8_t{0});
    QCOMPARE(end.state, TargetState::idle);
    QCOMPARE(end.fault, FaultCode::none);
    QCOMPARE(end.tick, std::uint64_t{57});
    RunEnd e;  // then the run's accounting (test_target_run_end checks its fields)
    QVERIFY(r.sink.next(e));
    QVERIFY(r.sink.frames.empty());  // and nothing after the run's end, though ticks went on
    QCOMPARE(r.backend.ends, 1);
    QCOMPARE(r.backend.ticks, 50L);
    QCOMPARE(r.session.tick(), std::uint64_t{67});

    // The next run restarts the numbering at 0; samples_per_frame 0 and too large: as many as fit.
    r.backend.end_after = 0;
    QVERIFY(r.start(1, 0));
    QCOMPARE(r.session.samples_per_frame(), 84u);  // 252 / 3
    r.send(Stop{});
    r.sink.frames.clear();
    QVERIFY(r.start(1, 200));
    QCOMPARE(r.session.samples_per_frame(), 84u);
    r.sink.frames.clear();
    r.ticks(84);
    QVERIFY(r.sink.next(t));
    QCOMPARE(t.sequence, 0u);
    QCOMPARE(t.sample_count, std::uint8_t{84});
  }

  void durationTicks() {
    Rig r;
    r.handshake();
    QVERIFY(r.start(1, 4, 10));
    r.ticks(20);
    std::vector<int> sizes;
    Telemetry t;
    while (!r.sink.frames.empty() && r.sink.frames.front().type == 0x41 && r.sink.next(t))
      sizes.push_back(t.sample_count);
    QCOMPARE(sizes, (std::vector<int>{4, 4, 2}));
    const Status s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0});
    QCOMPARE(s.state, TargetState::idle);
    QCOMPARE(r.backend.ticks, 10L);
    QCOMPARE(r.backend.ends, 1);
    QCOMPARE(r.session.state(), TargetState::idle);
  }

  void stopFlushesAndEnds() {
    Rig r;
    r.handshake();
    r.send(Stop{});  // idle: acknowledged, nothing else
    Status s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x23});
    QCOMPARE(s.result, CommandResult::ok);
    QVERIFY(r.sink.frames.empty());
    QVERIFY(r.start(2, 10));
    r.send(StartRun{});  // already running
    QCOMPARE(r.sink.status().result, CommandResult::busy);
    r.ticks(25);  // samples at 0, 2, ..., 24: 13 = one frame of 10 + 3 pending
    r.send(Stop{});
    Telemetry t;
    QVERIFY(r.sink.next(t));
    QCOMPARE(t.sample_count, std::uint8_t{10});
    QVERIFY(r.sink.next(t));
    QCOMPARE(t.sequence, 1u);
    QCOMPARE(t.sample_count, std::uint8_t{3});  // the partial batch, flushed
    s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0});  // the run's end ...
    QCOMPARE(s.state, TargetState::idle);
    RunEnd e;
    QVERIFY(r.sink.next(e));  // ... its accounting ...
    QCOMPARE(e.samples, std::uint64_t{13});
    s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x23});  // ... then the answer
    QCOMPARE(s.result, CommandResult::ok);
    QCOMPARE(s.state, TargetState::idle);
    QCOMPARE(r.backend.ends, 1);
    r.ticks(10);
    QVERIFY(r.sink.frames.empty());
    QCOMPARE(r.backend.ticks, 25L);

    r.backend.refuse = true;  // a refused start stays idle
    r.send(StartRun{});
    s = r.sink.status();
    QCOMPARE(s.result, CommandResult::invalid_value);
    QCOMPARE(s.state, TargetState::idle);
    QCOMPARE(r.backend.ends, 1);
  }

  void droppedTelemetryConsumesSequence() {
    Rig r;
    r.handshake();
    QVERIFY(r.start(1, 5));
    r.ticks(5);
    r.sink.drop_telemetry = true;
    r.ticks(10);
    r.sink.drop_telemetry = false;
    r.ticks(5);
    Telemetry t;
    QVERIFY(r.sink.next(t));
    QCOMPARE(t.sequence, 0u);
    QVERIFY(r.sink.next(t));
    QCOMPARE(t.sequence, 3u);  // 1 and 2 were dropped whole: the host sees a gap of 2
    QCOMPARE(t.tick, std::uint64_t{15});
    QCOMPARE(r.session.counters().telemetry_dropped, std::uint64_t{2});
    QCOMPARE(r.session.counters().telemetry_sent, std::uint64_t{2});
  }

  void watchdogRampsAndFaults() {
    Rig r;
    r.handshake();
    QVERIFY(r.start(1, 1));
    // Heartbeats every 50 ms keep a run alive for 1 s.
    for (int k = 0; k < 20; ++k) {
      r.ticks(250);
      r.send(Heartbeat{static_cast<std::uint32_t>(k)});
    }
    QVERIFY(!r.backend.supervisor.ramping());
    QCOMPARE(r.session.state(), TargetState::running);
    r.sink.frames.clear();
    // Silence: the ramp starts on the first tick more than 200 ms after the last heartbeat.
    const std::uint64_t last_hb = r.now_us;
    std::vector<float> scale;
    bool heartbeat_sent = false;
    while (r.session.state() == TargetState::running && r.now_us < last_hb + 1000000) {
      if (r.backend.supervisor.ramping() && !heartbeat_sent) {
        r.send(Heartbeat{99});  // too late: does not cancel the ramp
        heartbeat_sent = true;
      }
      r.ticks(1);
    }
    QVERIFY(heartbeat_sent);
    for (const auto& f : r.sink.frames)
      if (f.type == 0x41) {
        Telemetry t;
        QCOMPARE(decode_message(Frame{f.type, f.payload}, t), DecodeStatus::ok);
        scale.push_back(t.value(0, 1));
      }
    // 1000 ticks (200 ms) at full scale after the heartbeat, then 50 ramp ticks (49/50 ... 0).
    const std::size_t full = static_cast<std::size_t>(std::count(scale.begin(), scale.end(), 1.0f));
    QCOMPARE(full, std::size_t{1001});
    QCOMPARE(scale.size(), full + 50);
    for (std::size_t k = 0; k < 50; ++k)
      QVERIFY(std::abs(scale[full + k] - static_cast<float>(49 - k) / 50.0f) < 1e-6f);
    QCOMPARE(scale.back(), 0.0f);
    Status s{};
    for (const auto& f : r.sink.frames)
      if (f.type == 0x30) QCOMPARE(decode_message(Frame{f.type, f.payload}, s), DecodeStatus::ok);
    QCOMPARE(s.answers, std::uint8_t{0});
    QCOMPARE(s.state, TargetState::faulted);
    QCOMPARE(s.fault, FaultCode::heartbeat_timeout);
    QCOMPARE(r.session.counters().watchdog_trips, std::uint64_t{1});
    QCOMPARE(r.backend.ends, 1);
    r.sink.frames.clear();

    // Faulted: everything but STOP, HELLO, HEARTBEAT and PARAM_READ answers faulted.
    r.send(SelectController{ControllerKind::sgn});
    QCOMPARE(r.sink.status().result, CommandResult::faulted);
    r.send(StartRun{});
    s = r.sink.status();
    QCOMPARE(s.result, CommandResult::faulted);
    QCOMPARE(s.fault, FaultCode::heartbeat_timeout);
    r.send(ParamWrite{id_of("hosm_W"), 3.0});
    s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x11});
    QCOMPARE(s.result, CommandResult::faulted);
    r.send(SetReference{});
    QCOMPARE(r.sink.status().result, CommandResult::faulted);
    ParamValue v;
    r.send(ParamRead{id_of("hosm_W")});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.value, 8.0);
    r.send(Heartbeat{5});
    Heartbeat hb;
    QVERIFY(r.sink.next(hb));
    RunEnd e;  // after the echo, the faulted run's end again (the repeats of RUN_END)
    QVERIFY(r.sink.next(e));
    QCOMPARE(e.fault, FaultCode::heartbeat_timeout);
    r.send(Stop{});  // stops nothing: the fault stays latched
    s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x23});
    QCOMPARE(s.state, TargetState::faulted);
    r.send(ClearFault{});  // acknowledges the fault
    s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x26});
    QCOMPARE(s.result, CommandResult::ok);
    QCOMPARE(s.state, TargetState::idle);
    QCOMPARE(s.fault, FaultCode::none);
    QVERIFY(r.start(1, 0));
  }

  void backendFaultEndsTheRun() {
    Rig r;
    r.handshake();
    r.backend.end_after = 5;
    r.backend.end_fault = FaultCode::non_finite_state;
    QVERIFY(r.start(1, 0));
    r.ticks(10);
    Telemetry t;
    QVERIFY(r.sink.next(t));
    QCOMPARE(t.sample_count, std::uint8_t{5});  // the last tick's values are still a sample
    const Status s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0});
    QCOMPARE(s.state, TargetState::faulted);
    QCOMPARE(s.fault, FaultCode::non_finite_state);
    QCOMPARE(r.session.state(), TargetState::faulted);
  }

  void unknownAndMalformed() {
    Rig r;
    r.send_raw(0x7E, {1, 2, 3});  // before the handshake too
    Status s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x7E});
    QCOMPARE(s.result, CommandResult::unknown_message);
    r.handshake();
    r.send(Status{});  // a T->H message is nothing a target accepts
    s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x30});
    QCOMPARE(s.result, CommandResult::unknown_message);
    r.send_raw(0x22, {0, 0, 0, 0, 0, 0, 0});  // START_RUN with decimation 0
    s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x22});
    QCOMPARE(s.result, CommandResult::malformed);
    QCOMPARE(r.session.state(), TargetState::idle);
    r.send_raw(0x02, {1, 2, 3});  // HEARTBEAT one byte short
    s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x02});
    QCOMPARE(s.result, CommandResult::malformed);
    r.send_raw(0x20, {static_cast<std::uint8_t>(smc::control::kControllerCount)});  // no such controller
    QCOMPARE(r.sink.status().result, CommandResult::malformed);
    QCOMPARE(r.session.counters().malformed, std::uint64_t{3});
    QCOMPARE(r.session.counters().unknown, std::uint64_t{2});
    // Garbage between frames: the decoder resynchronises, the next frame is answered.
    const std::vector<std::uint8_t> junk{0xA5, 0x00, 0x13, 0x37};
    r.session.on_bytes(junk, r.now_us);
    r.send(Heartbeat{4});
    Heartbeat hb;
    QVERIFY(r.sink.next(hb));
    QCOMPARE(hb.counter, 4u);
    QVERIFY(r.session.decoder_counters().bytes_skipped >= 4);
  }

  void linkLostEndsRunAndHandshake() {
    Rig r;
    r.handshake();
    QVERIFY(r.start(1, 0));
    r.ticks(5);
    r.session.on_link_lost();
    QCOMPARE(r.backend.ends, 1);
    QCOMPARE(r.session.state(), TargetState::idle);
    QVERIFY(!r.session.handshaken());
    r.sink.frames.clear();
    r.ticks(5);
    QVERIFY(r.sink.frames.empty());
    r.send(StartRun{});
    QCOMPARE(r.sink.status().result, CommandResult::not_ready);
  }

  void counterCounts() {
    volatile std::size_t n = 100;
    const long before = g_allocations.load();
    {
      std::vector<double> v(n, 1.0);
      g_sink = v.data();
    }
    QCOMPARE(g_allocations.load() - before, 1L);
  }

  void sessionAllocatesNothing();
};

namespace {

// Counts and decodes frames without keeping them (no heap).
class CountingSink final : public ByteSink {
 public:
  bool write(std::span<const std::uint8_t> frame, bool) override {
    decoder.feed(frame, [&](const Frame& f) {
      ++frames;
      if (f.type == 0x41) {
        ++telemetry;
        if (decode_message(f, t) == DecodeStatus::ok) samples += t.sample_count;
      }
    });
    return true;
  }
  FrameDecoder decoder;
  Telemetry t;
  std::uint64_t frames = 0, telemetry = 0, samples = 0;
};

FakeBackend g_backend;
CountingSink g_counting;
std::array<std::uint8_t, 4 * kMaxFrameSize> g_in;

std::size_t put(std::size_t at, const auto& m) {
  return encode_message(m, std::span<std::uint8_t>(g_in).subspan(at));
}

}  // namespace

void TestTargetRun::sessionAllocatesNothing() {
  static TargetSession session(test_config(), g_backend, g_counting, ParamSet{}, ControllerKind::hosm);
  std::uint64_t now = 0;
  const long before = g_allocations.load();
  std::size_t n = put(0, host_hello());
  session.on_bytes(std::span<const std::uint8_t>(g_in.data(), n), now);
  n = put(0, StartRun{1, 0, 0});
  session.on_bytes(std::span<const std::uint8_t>(g_in.data(), n), now);
  constexpr long kTicks = 200000;
  for (long k = 0; k < kTicks; ++k) {
    session.on_tick(now);
    now += kTickUs;
    if (k % 250 == 0) {  // a heartbeat, a gain write and a read every 50 ms
      std::size_t at = put(0, Heartbeat{static_cast<std::uint32_t>(k)});
      at += put(at, ParamWrite{id_of("hosm_W"), 5.0 + static_cast<double>(k % 7)});
      at += put(at, ParamRead{id_of("i_dse_ref_A")});
      session.on_bytes(std::span<const std::uint8_t>(g_in.data(), at), now);
    }
  }
  n = put(0, Stop{});
  session.on_bytes(std::span<const std::uint8_t>(g_in.data(), n), now);
  const long allocations = g_allocations.load() - before;
  QCOMPARE(allocations, 0L);
  QCOMPARE(g_counting.samples, std::uint64_t{kTicks});
  QCOMPARE(g_counting.telemetry, std::uint64_t{(kTicks + 83) / 84});
  QCOMPARE(g_backend.gain_sets, 800);
  QCOMPARE(session.state(), TargetState::idle);
}

QTEST_APPLESS_MAIN(TestTargetRun)
#include "test_target_run.moc"
