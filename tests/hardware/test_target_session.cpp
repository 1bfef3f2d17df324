// TargetSession against a fake backend, through a loopback sink that decodes every frame it is given
// with protocol::FrameDecoder: the target side of docs/protocol.md ("Target behaviour") rule by rule -
// handshake gating, schema mismatch, heartbeats, parameter writes (refused, busy, read_only, gains
// staged to the next tick), SET_REFERENCE all-or-nothing, runs with their telemetry numbering, batch
// sizes and end, duration, STOP, the watchdog ramp and fault, unknown and malformed frames, the link
// going away, and zero heap allocations over a long run.
#include <QTest>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <vector>

#include "hardware/protocol/frame.h"
#include "hardware/protocol/messages.h"
#include "hardware/protocol/schema.h"
#include "hardware/target/session.h"

#include "tests/support/counting_new.h"

using namespace smc::protocol;
using smc::control::ControllerKind;
using smc::target::ByteSink;
using smc::target::TargetBackend;
using smc::target::TargetConfig;
using smc::target::TargetSession;

namespace {

constexpr std::uint64_t kTickUs = 200;  // 5 kHz

ParamId id_of(const char* key) {
  ParamId id{};
  find_param(key, id);
  return id;
}

// Channels: 0 the backend's tick index within the run, 1 the command scale, 2 the hosm_W it runs with.
class FakeBackend final : public TargetBackend {
 public:
  FakeBackend() {
    header_.channel_count = 3;
    header_.channels[0].name.assign("n");
    header_.channels[1].name.assign("scale");
    header_.channels[2].name.assign("W");
    header_.channels[2].unit.assign("1/s");
    for (std::size_t c = 0; c < 3; ++c) header_.channels[c].scale = 1.0f;
  }
  const TelemetryHeader& channels() const override { return header_; }
  ParamStatus check_write(ParamId id, double value) const override {
    return id == id_of("f_current_Hz") && value != 10000.0 ? ParamStatus::read_only : ParamStatus::ok;
  }
  CommandResult begin_run(const ParamSet& params, ControllerKind kind) override {
    ++begins;
    if (refuse) return CommandResult::invalid_value;
    gains = params.gains;
    run_kind = kind;
    n = 0;
    scale = 1.0f;
    running = true;
    return CommandResult::ok;
  }
  bool tick(std::span<float> v, FaultCode& fault) override {
    ++ticks;
    v[0] = static_cast<float>(n);
    v[1] = static_cast<float>(scale);
    v[2] = static_cast<float>(gains.hosm_W);
    ++n;
    fault = end_fault;
    return end_after == 0 || n < end_after;
  }
  void set_gains(const smc::control::ControllerGains& g) override {
    gains = g;
    ++gain_sets;
  }
  void set_command_scale(smc::control::real_t k) override { scale = k; }
  void end_run() override {
    ++ends;
    running = false;
  }

  TelemetryHeader header_{};
  smc::control::ControllerGains gains{};
  ControllerKind run_kind = ControllerKind::hosm;
  smc::control::real_t scale = 1;
  long n = 0, ticks = 0, end_after = 0;  ///< end_after > 0: tick() returns false on that tick
  FaultCode end_fault = FaultCode::none;
  bool refuse = false, running = false;
  int begins = 0, ends = 0, gain_sets = 0;
};

struct Captured {
  std::uint8_t type;
  std::vector<std::uint8_t> payload;
};

// Decodes every frame the session writes; a test pops them in order.
class LoopbackSink final : public ByteSink {
 public:
  bool write(std::span<const std::uint8_t> frame, bool droppable) override {
    if (droppable && drop_telemetry) return false;
    std::size_t delivered = 0;
    decoder.feed(frame, [&](const Frame& f) {
      ++delivered;
      frames.push_back({f.type, {f.payload.begin(), f.payload.end()}});
    });
    whole_frames = whole_frames && delivered == 1 && decoder.buffered() == 0;
    return true;
  }
  template <typename M>
  bool next(M& m) {
    if (frames.empty()) return false;
    const Captured c = frames.front();
    frames.pop_front();
    return decode_message(Frame{c.type, c.payload}, m) == DecodeStatus::ok;
  }
  Status status() {
    Status s{};
    s.answers = 0xFF;  // no STATUS decoded: fails every check of answers
    next(s);
    return s;
  }
  std::size_t count(MsgType t) const {
    std::size_t k = 0;
    for (const auto& f : frames) k += f.type == static_cast<std::uint8_t>(t);
    return k;
  }
  FrameDecoder decoder;
  std::deque<Captured> frames;
  bool drop_telemetry = false;
  bool whole_frames = true;  ///< every write() was exactly one valid frame
};

Hello host_hello(std::uint32_t hash = schema_hash()) {
  Hello h;
  h.role = Role::host;
  h.schema_hash = hash;
  h.firmware_id.assign("test host");
  return h;
}

TargetConfig test_config() {
  TargetConfig c;
  c.firmware_id = "fake target";
  c.tick_Hz = 5000;
  c.watchdog_us = 200000;
  c.ramp_ticks = 50;
  return c;
}

// A session over a fake backend and a loopback sink, with a clock advancing kTickUs per tick.
struct Rig {
  FakeBackend backend;
  LoopbackSink sink;
  TargetSession session{test_config(), backend, sink, ParamSet{}, ControllerKind::hosm};
  std::uint64_t now_us = 1000;

  template <typename M>
  void send(const M& m) {
    std::vector<std::uint8_t> f(kMaxFrameSize);
    f.resize(encode_message(m, f));
    session.on_bytes(f, now_us);
  }
  void send_raw(std::uint8_t type, std::vector<std::uint8_t> payload) {
    std::vector<std::uint8_t> f(kMaxFrameSize);
    f.resize(encode_frame(type, payload, f));
    session.on_bytes(f, now_us);
  }
  void ticks(long n) {
    for (long k = 0; k < n; ++k) {
      session.on_tick(now_us);
      now_us += kTickUs;
    }
  }
  void handshake() {
    send(host_hello());
    sink.frames.clear();
  }
  // Starts a run and consumes its STATUS ok.
  bool start(std::uint16_t decimation, std::uint8_t spf, std::uint32_t duration = 0) {
    send(StartRun{decimation, spf, duration});
    const Status s = sink.status();
    return s.answers == 0x22 && s.result == CommandResult::ok && s.state == TargetState::running;
  }
};

}  // namespace

class TestTargetSession : public QObject {
  Q_OBJECT
 private slots:
  void handshakeGatesCommands() {
    Rig r;
    QVERIFY(!r.session.handshaken());
    r.send(ParamRead{{ParamTable::controller_gains, 0}});
    Status s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x10});
    QCOMPARE(s.result, CommandResult::not_ready);
    r.send(ParamWrite{{ParamTable::controller_gains, 0}, 2.0});
    s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x11});
    QCOMPARE(s.result, CommandResult::not_ready);
    r.send(SelectController{ControllerKind::ppi});
    QCOMPARE(r.sink.status().result, CommandResult::not_ready);
    r.send(StartRun{});
    QCOMPARE(r.sink.status().result, CommandResult::not_ready);
    r.send(Stop{});
    QCOMPARE(r.sink.status().result, CommandResult::not_ready);
    QCOMPARE(r.backend.begins, 0);

    r.send(host_hello());
    Hello h;
    QVERIFY(r.sink.next(h));
    QCOMPARE(h.role, Role::target);
    QCOMPARE(h.schema_hash, schema_hash());
    QCOMPARE(h.tick_Hz, 5000u);
    QCOMPARE(h.max_payload, std::uint16_t{1024});
    QCOMPARE(QByteArray(h.firmware_id.c_str()), QByteArray("fake target"));
    TelemetryHeader th;
    QVERIFY(r.sink.next(th));
    QVERIFY(th == r.backend.header_);
    QVERIFY(r.sink.frames.empty());
    QVERIFY(r.session.handshaken());
    r.send(ParamRead{id_of("hosm_W")});
    ParamValue v;
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::ok);
    QCOMPARE(v.value, 8.0);
    QVERIFY(r.sink.whole_frames);
  }

  void schemaMismatchIsAnsweredButNotReady() {
    Rig r;
    r.send(host_hello(schema_hash() + 1));
    Hello h;
    QVERIFY(r.sink.next(h));  // answered, so the host can show the reason
    TelemetryHeader th;
    QVERIFY(r.sink.next(th));
    QVERIFY(!r.session.handshaken());
    r.send(SelectController{ControllerKind::sgn});
    QCOMPARE(r.sink.status().result, CommandResult::not_ready);
    QCOMPARE(r.session.controller(), ControllerKind::hosm);
    r.handshake();
    QVERIFY(r.session.handshaken());
    Hello loop = host_hello();
    loop.role = Role::target;  // a loopback: our own HELLO
    r.send(loop);
    QVERIFY(!r.session.handshaken());
    r.sink.frames.clear();
    r.send(SelectController{ControllerKind::sgn});
    QCOMPARE(r.sink.status().result, CommandResult::not_ready);
  }

  void heartbeatIsEchoed() {
    Rig r;
    for (const std::uint32_t c : {0u, 1u, 0xDEADBEEFu}) {  // before the handshake too
      r.send(Heartbeat{c});
      Heartbeat back;
      QVERIFY(r.sink.next(back));
      QCOMPARE(back.counter, c);
    }
    QVERIFY(r.sink.frames.empty());
  }

  void paramWrites() {
    Rig r;
    r.handshake();
    const ParamId w = id_of("hosm_W");
    ParamValue v;
    r.send(ParamWrite{w, 9.0});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::ok);
    QCOMPARE(v.value, 9.0);
    r.send(ParamWrite{w, 2e4});  // (0, 1e4]
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::above_max);
    QCOMPARE(v.value, 9.0);  // unchanged
    r.send(ParamWrite{w, std::nan("")});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::not_a_number);
    QCOMPARE(v.value, 9.0);
    r.send(ParamWrite{{ParamTable::controller_gains, 9999}, 1.0});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::unknown_row);
    r.send(ParamWrite{{static_cast<ParamTable>(7), 0}, 1.0});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::unknown_table);
    QCOMPARE(r.session.params().gains.hosm_W, smc::control::real_t(9));

    // read_only: the backend's own rule, after the table's range check.
    const ParamId fi = id_of("f_current_Hz");
    r.send(ParamWrite{fi, 20000.0});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::read_only);
    QCOMPARE(v.value, 10000.0);
    r.send(ParamWrite{fi, 1e9});  // the range check comes first
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::above_max);
    r.send(ParamWrite{fi, 10000.0});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::ok);

    // During a run: drive and reference busy (unchanged), gains accepted.
    const ParamId ids = id_of("i_dse_ref_A");
    const ParamId amp = id_of("cos_A_rad");
    QVERIFY(r.start(1, 0));
    r.send(ParamWrite{ids, 5.0});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::busy);
    QCOMPARE(v.value, 8.8);
    r.send(ParamWrite{amp, 1.0});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::busy);
    QCOMPARE(v.value, 2.5);
    r.send(ParamWrite{w, 7.0});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.status, ParamStatus::ok);
    QCOMPARE(v.value, 7.0);
    r.send(ParamRead{ids});
    QVERIFY(r.sink.next(v));
    QCOMPARE(v.value, 8.8);
  }

  void gainWriteAppliesAtTheNextTick() {
    Rig r;
    r.handshake();
    QVERIFY(r.start(1, 1));  // one sample per frame: each tick's values in its own frame
    r.ticks(3);
    r.send(ParamWrite{id_of("hosm_W"), 5.0});
    QCOMPARE(r.backend.gain_sets, 0);  // staged, not applied between ticks
    QCOMPARE(r.backend.gains.hosm_W, smc::control::real_t(8));
    r.ticks(2);
    QCOMPARE(r.backend.gain_sets, 1);  // once, at the first boundary
    std::vector<float> w;
    while (!r.sink.frames.empty()) {
      Telemetry t;
      if (r.sink.frames.front().type == 0x41 && r.sink.next(t))
        w.push_back(t.value(0, 2));
      else
        r.sink.frames.pop_front();
    }
    QCOMPARE(w, (std::vector<float>{8, 8, 8, 5, 5}));  // tick 3 (the 4th) already runs with the new gain
  }

  void setReferenceAllOrNothing() {
    Rig r;
    r.handshake();
    SetReference m;
    m.params.cos_A_rad = 1.0;
    m.params.cos_T_s = 0.0;  // (0, 1e3]: invalid
    r.send(m);
    Status s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x21});
    QCOMPARE(s.result, CommandResult::invalid_value);
    QCOMPARE(r.session.params().reference.cos_A_rad, smc::control::real_t(2.5));  // none applied
    m.params.cos_T_s = 2.0;
    m.params.ref_kind = 2;
    r.send(m);
    QCOMPARE(r.sink.status().result, CommandResult::ok);
    QCOMPARE(r.session.params().reference.cos_A_rad, smc::control::real_t(1));
    QCOMPARE(r.session.params().reference.cos_T_s, smc::control::real_t(2));
    QCOMPARE(r.session.params().reference.ref_kind, smc::control::real_t(2));
    QVERIFY(r.start(1, 0));
    r.send(SetReference{});
    QCOMPARE(r.sink.status().result, CommandResult::busy);
    QCOMPARE(r.session.params().reference.cos_A_rad, smc::control::real_t(1));
  }

  void selectController() {
    Rig r;
    r.handshake();
    r.send(SelectController{ControllerKind::slotine});
    Status s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x20});
    QCOMPARE(s.result, CommandResult::ok);
    QCOMPARE(s.controller, ControllerKind::slotine);
    QVERIFY(r.start(1, 0));
    QCOMPARE(r.backend.run_kind, ControllerKind::slotine);
    r.send(SelectController{ControllerKind::ppi});
    QCOMPARE(r.sink.status().result, CommandResult::busy);
    QCOMPARE(r.session.controller(), ControllerKind::slotine);
  }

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
    QVERIFY(!r.session.ramping());
    QCOMPARE(r.session.state(), TargetState::running);
    r.sink.frames.clear();
    // Silence: the ramp starts on the first tick more than 200 ms after the last heartbeat.
    const std::uint64_t last_hb = r.now_us;
    std::vector<float> scale;
    bool heartbeat_sent = false;
    while (r.session.state() == TargetState::running && r.now_us < last_hb + 1000000) {
      if (r.session.ramping() && !heartbeat_sent) {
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
    r.send(Stop{});  // acknowledges the fault
    s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x23});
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
    r.send_raw(0x20, {7});  // no such controller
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

void TestTargetSession::sessionAllocatesNothing() {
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

QTEST_APPLESS_MAIN(TestTargetSession)
#include "test_target_session.moc"
