#pragma once
// The test rig of the target session tests: a fake backend, a loopback sink that decodes every frame
// the session writes, and helpers to send host frames and run ticks.
#include <QTest>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <limits>
#include <vector>

#include "control/drive.h"
#include "hardware/protocol/frame.h"
#include "hardware/protocol/messages.h"
#include "hardware/protocol/schema.h"
#include "hardware/target/session.h"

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
// Its supervision (gain mailbox, watchdog, ramp) is the drive's own, control::DriveSupervisor.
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
  CommandResult begin_run(const ParamSet& params, ControllerKind kind,
                          const smc::target::RunSetup& sup) override {
    ++begins;
    if (refuse) return CommandResult::invalid_value;
    gains = params.gains;
    run_kind = kind;
    n = 0;
    scale = 1.0f;
    supervisor.configure(sup.watchdog_ticks, sup.ramp_ticks);
    running = true;
    return CommandResult::ok;
  }
  bool tick(std::span<float> v, FaultCode& fault) override {
    ++ticks;
    const smc::control::ControllerGains before = gains;
    scale = supervisor.on_position_tick(gains);
    if (std::memcmp(&before, &gains, sizeof gains) != 0) ++gain_sets;
    v[0] = static_cast<float>(n);
    v[1] = static_cast<float>(scale);
    v[2] = static_cast<float>(gains.hosm_W);
    ++n;
    fault = end_fault;
    if (supervisor.tripped()) {
      fault = FaultCode::heartbeat_timeout;
      return false;
    }
    return end_after == 0 || n < end_after;
  }
  bool post_gains(const smc::control::ControllerGains& g) override { return supervisor.post_gains(g); }
  void feed_watchdog() override { supervisor.feed(); }
  // PIL: answers step k with v_ds = 2 * theta, after `pil_latency` polls (an interrupt's delay).
  bool pil_submit(const PilSensors& in) override {
    if (pil_pending) return false;
    pil_pending = true;
    pil_in = in;
    pil_wait = pil_latency;
    return true;
  }
  bool pil_poll(PilCommand& c, FaultCode& fault) override {
    if (!pil_pending || pil_wait-- > 0) return false;
    pil_pending = false;
    c = PilCommand{};
    c.step = pil_in.step;
    c.v_ds_V = 2.0f * pil_in.theta_rad;
    fault = FaultCode::none;
    return true;
  }
  void stats(TargetStats& s) const override {
    s.clock_Hz = 1000;
    s.control_ticks = static_cast<std::uint64_t>(ticks);
  }
  void end_run() override {
    ++ends;
    running = false;
  }

  TelemetryHeader header_{};
  smc::control::DriveSupervisor supervisor;
  smc::control::ControllerGains gains{};
  ControllerKind run_kind = ControllerKind::hosm;
  smc::control::real_t scale = 1;
  long n = 0, ticks = 0, end_after = 0;  ///< end_after > 0: tick() returns false on that tick
  FaultCode end_fault = FaultCode::none;
  bool refuse = false, running = false;
  PilSensors pil_in{};
  bool pil_pending = false;
  int pil_latency = 0, pil_wait = 0;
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
  bool start(std::uint16_t decimation, std::uint8_t spf, std::uint32_t duration = 0,
             RunMode mode = RunMode::own_plant) {
    send(StartRun{decimation, spf, duration, mode});
    const Status s = sink.status();
    return s.answers == 0x22 && s.result == CommandResult::ok && s.state == TargetState::running;
  }
};

}  // namespace
