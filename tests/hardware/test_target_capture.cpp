// The target's triggered capture (hardware/target/capture.h, docs/protocol.md "Triggered capture")
// through TargetSession against the fake backend of target_rig.h, whose channel 0 is the tick index n
// within the run (so a capture's samples say which ticks they are): every tick around the trigger
// with telemetry decimated by 10, the trigger sample crossing the level, the pre-trigger count from
// this run only, the edges, force, auto, normal mode's re-arming, a run ending while triggered, the
// refusals, and the transfer held back while the sink has a backlog.
#include "hardware/protocol/capture.h"
#include "target_rig.h"

namespace {

// The loopback sink with a backlog the test sets (the session sends CAPTURE_DATA only below
// kCaptureBacklogBytes).
class BacklogSink final : public ByteSink {
 public:
  bool write(std::span<const std::uint8_t> frame, bool droppable) override {
    return inner.write(frame, droppable);
  }
  std::size_t backlog() const override { return backlog_bytes; }
  LoopbackSink inner;
  std::size_t backlog_bytes = 0;
};

constexpr std::size_t kRingSamples = 256;

struct CaptureRig {
  FakeBackend backend;
  BacklogSink sink;
  std::vector<float> ring = std::vector<float>(kRingSamples * 3);
  TargetConfig config = [this] {
    TargetConfig c = test_config();
    c.capture_storage = ring;
    return c;
  }();
  TargetSession session{config, backend, sink, ParamSet{}, ControllerKind::hosm};
  std::uint64_t now_us = 1000;

  template <typename M>
  void send(const M& m) {
    std::vector<std::uint8_t> f(kMaxFrameSize);
    f.resize(encode_message(m, f));
    session.on_bytes(f, now_us);
  }
  void ticks(long n, bool heartbeat = true) {
    for (long k = 0; k < n; ++k) {
      if (heartbeat && k % 50 == 0) send(Heartbeat{static_cast<std::uint32_t>(k)});
      session.on_tick(now_us);
      now_us += kTickUs;
    }
  }
  void handshake() {
    send(host_hello());
    sink.inner.frames.clear();
  }
  CaptureStatus arm(const CaptureArm& a) {
    send(a);
    return status();
  }
  CaptureStatus status() {
    CaptureStatus s{};
    s.answers = 0xFF;
    while (!sink.inner.frames.empty()) {
      if (sink.inner.frames.front().type == static_cast<std::uint8_t>(MsgType::capture_status)) {
        sink.inner.next(s);
        return s;
      }
      sink.inner.frames.pop_front();
    }
    return s;
  }
  std::uint64_t start(std::uint16_t decimation, std::uint32_t duration = 0) {
    const std::uint64_t first = session.tick();
    send(StartRun{decimation, 0, duration, RunMode::own_plant});
    return first;
  }
};

// Every frame of one type the sink holds, in order (the others are dropped).
template <typename M>
std::vector<M> take_all(LoopbackSink& sink) {
  std::vector<M> out;
  while (!sink.frames.empty()) {
    const Captured c = sink.frames.front();
    sink.frames.pop_front();
    M m;
    if (c.type == static_cast<std::uint8_t>(M::kType) &&
        decode_message(Frame{c.type, c.payload}, m) == DecodeStatus::ok)
      out.push_back(m);
  }
  return out;
}

CaptureArm arm_on(std::uint8_t channel, float level, CaptureEdge edge, std::uint16_t pre, std::uint16_t post,
                  CaptureMode mode = CaptureMode::single, std::uint32_t auto_ticks = 0) {
  CaptureArm a;
  a.channel = channel;
  a.level = level;
  a.edge = edge;
  a.mode = mode;
  a.pre_samples = pre;
  a.post_samples = post;
  a.auto_ticks = auto_ticks;
  return a;
}

// The samples of one capture's frames: value of channel c of sample k; checks the frames tile 0..total.
std::vector<std::vector<float>> samples_of(const std::vector<CaptureData>& frames, std::uint32_t id) {
  std::vector<std::vector<float>> out;
  for (const auto& d : frames) {
    if (d.capture != id) continue;
    if (d.offset != out.size()) return {};  // not contiguous, in order
    for (std::size_t k = 0; k < d.sample_count; ++k) {
      std::vector<float> row(d.channel_count);
      for (std::size_t c = 0; c < d.channel_count; ++c) row[c] = d.value(k, c);
      out.push_back(row);
    }
  }
  return out;
}

}  // namespace

class TestTargetCapture : public QObject {
  Q_OBJECT
 private slots:
  void everyTickAroundTheTriggerWithDecimatedTelemetry() {
    CaptureRig r;
    r.handshake();
    const CaptureStatus a = r.arm(arm_on(0, 100.5f, CaptureEdge::rising, 50, 30));
    QCOMPARE(a.answers, static_cast<std::uint8_t>(MsgType::capture_arm));
    QCOMPARE(a.result, CommandResult::ok);
    QCOMPARE(a.state, CaptureState::armed);
    QCOMPARE(a.capacity_samples, std::uint16_t{kRingSamples});
    const std::uint64_t first = r.start(10, 300);
    r.ticks(400);
    // Telemetry, decimated: only every tenth n.
    std::deque<Captured> all = r.sink.inner.frames;
    const auto telemetry = take_all<Telemetry>(r.sink.inner);
    QVERIFY(!telemetry.empty());
    for (const auto& t : telemetry) QCOMPARE(t.decimation, std::uint16_t{10});
    r.sink.inner.frames = all;
    const auto statuses = take_all<CaptureStatus>(r.sink.inner);
    r.sink.inner.frames = all;
    const auto data = take_all<CaptureData>(r.sink.inner);
    // triggered (at n = 101), transferring (30 samples later), idle (single, after the transfer).
    QCOMPARE(statuses.size(), std::size_t{3});
    QCOMPARE(statuses[0].state, CaptureState::triggered);
    QCOMPARE(statuses[1].state, CaptureState::transferring);
    QCOMPARE(statuses[2].state, CaptureState::idle);
    QCOMPARE(statuses[1].cause, CaptureCause::level);
    QCOMPARE(statuses[1].trigger_tick, first + 101);
    QVERIFY(!data.empty());
    QCOMPARE(data.size(), std::size_t{1});  // a frame holds 83 samples of 3 channels
    const auto s = samples_of(data, 1);
    QCOMPARE(s.size(), std::size_t{80});
    QCOMPARE(data.front().pre_samples, std::uint16_t{50});
    QCOMPARE(data.front().trigger_tick, first + 101);
    for (std::size_t k = 0; k < s.size(); ++k) QCOMPARE(s[k][0], static_cast<float>(51 + k));  // every tick
    QVERIFY(s[49][0] < 100.5f && s[50][0] >= 100.5f);  // the trigger sample crosses the level
    QCOMPARE(r.session.counters().captures, std::uint64_t{1});
  }

  void preTriggerSamplesComeFromThisRun() {
    CaptureRig r;
    r.handshake();
    QCOMPARE(r.arm(arm_on(0, 10.5f, CaptureEdge::rising, 50, 5)).result, CommandResult::ok);
    r.start(1, 40);  // n 0..39: the crossing at 11 comes before 50 samples are in
    r.ticks(60);
    QCOMPARE(take_all<CaptureData>(r.sink.inner).size(), std::size_t{0});
    QCOMPARE(r.session.capture().state(), CaptureState::armed);  // still armed between runs
    r.start(1, 100);  // the ring starts empty again: again no trigger at n = 11
    r.ticks(120);
    QCOMPARE(take_all<CaptureData>(r.sink.inner).size(), std::size_t{0});
    QCOMPARE(r.arm(arm_on(0, 60.5f, CaptureEdge::rising, 50, 5)).result, CommandResult::ok);
    const std::uint64_t first = r.start(1, 100);
    r.ticks(120);
    const auto s = samples_of(take_all<CaptureData>(r.sink.inner), 1);
    QCOMPARE(s.size(), std::size_t{55});
    QCOMPARE(s.front()[0], 11.0f);  // n 11 .. 65: 50 before the trigger sample 61
    (void)first;
  }

  void edges() {
    // either: the rising crossing of n triggers it; falling: never on a rising signal.
    CaptureRig r;
    r.handshake();
    QCOMPARE(r.arm(arm_on(0, 20.5f, CaptureEdge::falling, 5, 5)).result, CommandResult::ok);
    r.start(1, 60);
    r.ticks(80);
    QCOMPARE(take_all<CaptureData>(r.sink.inner).size(), std::size_t{0});
    QCOMPARE(r.arm(arm_on(0, 20.5f, CaptureEdge::either, 5, 5)).result, CommandResult::ok);
    r.start(1, 60);
    r.ticks(80);
    auto s = samples_of(take_all<CaptureData>(r.sink.inner), 1);
    QCOMPARE(s.size(), std::size_t{10});
    QCOMPARE(s[5][0], 21.0f);
    // falling: the watchdog's torque ramp (channel 1, 1 -> 0 without heartbeats) through 0.5.
    QCOMPARE(r.arm(arm_on(1, 0.5f, CaptureEdge::falling, 10, 10)).result, CommandResult::ok);
    r.start(1, 0);
    r.ticks(1200, false);
    s = samples_of(take_all<CaptureData>(r.sink.inner), 2);
    QCOMPARE(s.size(), std::size_t{20});
    QVERIFY(s[9][1] > 0.5f && s[10][1] <= 0.5f);
  }

  void forceAutoAndNormal() {
    CaptureRig r;
    r.handshake();
    send_command_is(r, CaptureAction::force, CommandResult::busy);  // nothing armed
    QCOMPARE(r.arm(arm_on(0, 1e9f, CaptureEdge::rising, 40, 10)).result, CommandResult::ok);
    r.start(1, 0);
    r.ticks(20);
    send_command_is(r, CaptureAction::force, CommandResult::ok);
    r.ticks(40);
    const auto forced = take_all<CaptureData>(r.sink.inner);
    const auto s = samples_of(forced, 1);
    QCOMPARE(s.size(), std::size_t{30});  // only the 20 samples in the ring before it
    QCOMPARE(forced.front().cause, CaptureCause::forced);
    QCOMPARE(forced.front().pre_samples, std::uint16_t{20});
    r.send(Stop{});
    // auto: no crossing, a capture every 100 armed samples (and re-armed: normal behaviour).
    QCOMPARE(r.arm(arm_on(0, 1e9f, CaptureEdge::rising, 10, 10, CaptureMode::automatic, 100)).result,
             CommandResult::ok);
    r.start(1, 0);
    r.ticks(500);
    const auto autos = take_all<CaptureData>(r.sink.inner);
    QVERIFY(samples_of(autos, 2).size() == 20 && samples_of(autos, 3).size() == 20);
    QCOMPARE(autos.front().cause, CaptureCause::timeout);
    QCOMPARE(samples_of(autos, 2)[10][0], 99.0f);  // the 100th sample armed
    send_command_is(r, CaptureAction::disarm, CommandResult::ok);
    QCOMPARE(r.session.capture().state(), CaptureState::idle);
  }

  void runEndingWhileTriggeredSendsWhatItHas() {
    CaptureRig r;
    r.handshake();
    QCOMPARE(r.arm(arm_on(0, 90.5f, CaptureEdge::rising, 10, 50)).result, CommandResult::ok);
    r.start(1, 100);  // ends 9 samples after the trigger sample 91
    r.ticks(150);
    const auto data = take_all<CaptureData>(r.sink.inner);
    const auto s = samples_of(data, 1);
    QCOMPARE(s.size(), std::size_t{19});
    QCOMPARE(s.back()[0], 99.0f);
    QCOMPARE(data.front().total_samples, std::uint16_t{19});
  }

  void refusals() {
    CaptureRig r;
    r.send(arm_on(0, 1.0f, CaptureEdge::rising, 1, 1));  // before the handshake
    Status st{};
    QVERIFY(r.sink.inner.next(st));
    QCOMPARE(st.answers, static_cast<std::uint8_t>(MsgType::capture_arm));
    QCOMPARE(st.result, CommandResult::not_ready);
    r.handshake();
    QCOMPARE(r.arm(arm_on(3, 1.0f, CaptureEdge::rising, 1, 1)).result,
             CommandResult::invalid_value);  // 3 channels
    const CaptureStatus big = r.arm(arm_on(0, 1.0f, CaptureEdge::rising, kRingSamples, 1));
    QCOMPARE(big.result, CommandResult::invalid_value);
    QCOMPARE(big.capacity_samples, std::uint16_t{kRingSamples});
    QCOMPARE(r.arm(arm_on(0, 1.0f, CaptureEdge::rising, kRingSamples - 1, 1)).result, CommandResult::ok);
    // The codec refuses post 0, a non-finite level, auto without a timeout.
    std::vector<std::uint8_t> f(kMaxFrameSize);
    QCOMPARE(encode_message(arm_on(0, 1.0f, CaptureEdge::rising, 1, 0), f), std::size_t{0});
    QCOMPARE(encode_message(arm_on(0, std::nanf(""), CaptureEdge::rising, 1, 1), f), std::size_t{0});
    QCOMPARE(encode_message(arm_on(0, 1.0f, CaptureEdge::rising, 1, 1, CaptureMode::automatic, 0), f),
             std::size_t{0});
    // A target without capture storage.
    Rig plain;
    plain.handshake();
    plain.send(arm_on(0, 1.0f, CaptureEdge::rising, 1, 1));
    CaptureStatus none{};
    QVERIFY(plain.sink.next(none));
    QCOMPARE(none.result, CommandResult::invalid_value);
    QCOMPARE(none.capacity_samples, std::uint16_t{0});
  }

  void transferWaitsForTheBacklog() {
    CaptureRig r;
    r.handshake();
    QCOMPARE(r.arm(arm_on(0, 10.5f, CaptureEdge::rising, 10, 200)).result, CommandResult::ok);
    r.sink.backlog_bytes = smc::target::kCaptureBacklogBytes + 1;
    r.start(1, 400);
    r.ticks(300);
    QCOMPARE(r.session.capture().state(), CaptureState::transferring);
    QCOMPARE(r.sink.inner.count(MsgType::capture_data), std::size_t{0});  // held back
    QVERIFY(r.sink.inner.count(MsgType::telemetry) > 0);                  // telemetry is not
    r.sink.backlog_bytes = 0;
    r.sink.inner.frames.clear();
    r.session.on_tick(r.now_us);  // at most one CAPTURE_DATA a tick
    QCOMPARE(r.sink.inner.count(MsgType::capture_data), std::size_t{1});
    r.ticks(20);
    QCOMPARE(samples_of(take_all<CaptureData>(r.sink.inner), 1).size(), std::size_t{210});
    QCOMPARE(r.session.capture().state(), CaptureState::idle);
  }

 private:
  static void send_command_is(CaptureRig& r, CaptureAction a, CommandResult expected) {
    r.send(CaptureCommand{a});
    const CaptureStatus s = r.status();
    QCOMPARE(s.answers, static_cast<std::uint8_t>(MsgType::capture_command));
    QCOMPARE(s.result, expected);
  }
};

QTEST_APPLESS_MAIN(TestTargetCapture)
#include "test_target_capture.moc"
