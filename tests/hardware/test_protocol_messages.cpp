// Typed messages: encode -> frame -> decoder -> decode round trip of every message, the example
// frames of docs/protocol.md byte for byte (expected bytes written out here, computed independently),
// malformed payloads refused, structs the protocol does not allow refused by the encoder, and the
// handshake check.
#include <QTest>
#include <cmath>
#include <cstdint>
#include <vector>

#include "hardware/protocol/frame.h"
#include "hardware/protocol/idl.h"
#include "hardware/protocol/messages.h"
#include "tests/support/encode_frame.h"

using namespace smc::protocol;
using smc::control::ControllerKind;

namespace {

using smc::test::Bytes;
using smc::test::encode;

// Runs the frame through a decoder (byte by byte) and decodes the one frame it yields.
template <typename M>
bool round_trip(const M& m, M& back) {
  const Bytes f = encode(m);
  if (f.empty()) return false;
  FrameDecoder d;
  int frames = 0;
  DecodeStatus status = DecodeStatus::malformed;
  for (std::size_t i = 0; i < f.size(); ++i)
    d.feed(std::span(f).subspan(i, 1), [&](const Frame& fr) {
      ++frames;
      status = decode_message(fr, back);
    });
  return frames == 1 && status == DecodeStatus::ok;
}

template <typename M>
void check_round_trip(const M& m) {
  M back{};
  QVERIFY(round_trip(m, back));
  QVERIFY(back == m);
}

// The decoder's verdict on `payload` sent as a frame of type M::kType.
template <typename M>
DecodeStatus decode_payload(const Bytes& payload) {
  M m{};
  return decode_message(Frame{static_cast<std::uint8_t>(M::kType), payload}, m);
}

template <typename M>
Bytes payload_of(const M& m) {
  const Bytes f = encode(m);
  return Bytes(f.begin() + kHeaderSize, f.end() - kCrcSize);
}

// The decoder accepts `payload` exactly, and refuses it one byte shorter and one byte longer.
template <typename M>
void check_exact_length(const M& m) {
  Bytes p = payload_of(m);
  QCOMPARE(decode_payload<M>(p), DecodeStatus::ok);
  p.push_back(0);
  QCOMPARE(decode_payload<M>(p), DecodeStatus::malformed);
  p.pop_back();
  if (!p.empty()) {
    p.pop_back();
    QCOMPARE(decode_payload<M>(p), DecodeStatus::malformed);
  }
}

Hello example_hello() {
  Hello h;
  h.protocol_version = 3;  // the documented example frame (docs/protocol.md, example 5), fixed bytes
  h.role = Role::target;
  h.schema_hash = 0x12345678;
  h.tick_Hz = 10000;
  h.max_payload = 1024;
  h.firmware_id.assign("smc-target");
  return h;
}

TelemetryHeader example_header() {
  TelemetryHeader h;
  h.channel_count = 2;
  h.channels[0].name.assign("theta_err");
  h.channels[0].unit.assign("rad");
  h.channels[0].scale = 1.0f;
  h.channels[1].name.assign("i_qse_ref");
  h.channels[1].unit.assign("A");
  h.channels[1].scale = 0.5f;
  return h;
}

Telemetry example_telemetry() {
  Telemetry t;
  t.sequence = 7;
  t.tick = 1000;
  t.decimation = 2;
  t.channel_count = 2;
  t.sample_count = 2;
  t.values[0] = 1.0f;
  t.values[1] = -0.5f;
  t.values[2] = 0.25f;
  t.values[3] = 2.0f;
  return t;
}

// docs/protocol.md example 15: the end of a 10,000-sample run at decimation 1 (21 samples a frame).
RunEnd example_run_end() {
  return RunEnd{1, 1000, 10999, 1, 10000, 477, TargetState::idle, FaultCode::none};
}

}  // namespace

class TestProtocolMessages : public QObject {
  Q_OBJECT
 private slots:
  void roundTripEveryMessage() {
    check_round_trip(example_hello());
    Hello host;
    host.role = Role::host;
    host.schema_hash = 0xFFFFFFFF;
    host.firmware_id.assign(std::string(kFirmwareIdMax, 'x'));  // the longest identity
    check_round_trip(host);
    check_round_trip(Heartbeat{0xDEADBEEF});
    check_round_trip(ParamRead{{ParamTable::drive, 11}});
    check_round_trip(ParamWrite{{ParamTable::controller_gains, 5}, std::numeric_limits<double>::infinity()});
    check_round_trip(ParamWrite{{static_cast<ParamTable>(200), 65535}, -1.25e-300});  // unknown id: answered
    check_round_trip(ParamValue{{ParamTable::reference, 3}, ParamStatus::below_min, 0.1});
    check_round_trip(ParamValue{{ParamTable::drive, 0}, ParamStatus::busy, 8.8});
    check_round_trip(ParamValue{{ParamTable::drive, 2}, ParamStatus::read_only, 10000.0});
    for (const auto kind : smc::control::kAllControllerKinds) check_round_trip(SelectController{kind});
    SetReference ref;
    ref.params.ref_kind = 3;
    ref.params.trap_distance_rad = -7.5;
    ref.params.sin_frequency_Hz = 0.1;
    check_round_trip(ref);
    check_round_trip(StartRun{5, 10, 20000});
    check_round_trip(StartRun{});
    check_round_trip(StartRun{1, 0, 0, RunMode::pil});
    check_round_trip(PilSensors{7, 1.5f, -2.25f, 3.125f, -0.5f, 300.0f});
    check_round_trip(PilSensors{0xFFFFFFFFu, -3.4e38f, 0, 0, 0, 0});
    check_round_trip(PilCommand{9, 100.0f, -50.0f, 9.0f, -0.25f, 1.0f, 8.8f, 12.0f, -3.0f,
                                static_cast<std::uint8_t>(kPilCurrentLimited | kPilPositionTick)});
    check_round_trip(GetStats{});
    check_round_trip(TargetStats{25000000, 10000, 123456789012ull, 3, 4100, 5200, 4000, 120, 2048, 16384, 7});
    check_round_trip(Stop{});
    check_round_trip(example_run_end());
    check_round_trip(RunEnd{2, 20000, 20040, 4, 11, 2, TargetState::faulted, FaultCode::heartbeat_timeout});
    check_round_trip(
        RunEnd{3, 77, 77, 1, 0, 0, TargetState::idle, FaultCode::none});  // stopped before a tick
    check_round_trip(RunEnd{0xFFFFFFFFu, 0, 0xFFFFFFFFFFFFFFFCull, 2, 0x7FFFFFFFFFFFFFFFull, 0xFFFFFFFFu,
                            TargetState::idle, FaultCode::none});
    check_round_trip(Status{TargetState::running, FaultCode::none, 0x22, CommandResult::ok,
                            ControllerKind::reaching_law, 0x0102030405060708ull});
    check_round_trip(Status{TargetState::faulted, FaultCode::heartbeat_timeout, 0, CommandResult::faulted,
                            ControllerKind::ppi, 1});
    check_round_trip(example_header());
    TelemetryHeader full;  // the largest header: 32 channels, longest names and units
    full.channel_count = kMaxChannels;
    for (std::size_t i = 0; i < kMaxChannels; ++i) {
      full.channels[i].name.assign(std::string(kChannelNameMax, static_cast<char>('a' + i % 26)));
      full.channels[i].unit.assign(std::string(kChannelUnitMax, 'u'));
      full.channels[i].scale = 1.0f / static_cast<float>(i + 1);
    }
    QVERIFY(encode(full).size() <= kMaxFrameSize);
    check_round_trip(full);
    check_round_trip(example_telemetry());
    Telemetry t;  // 12 channels x 21 samples: a full frame
    t.sequence = 0xFFFFFFFF;
    t.tick = 0xFFFFFFFFFFFFull;
    t.decimation = 1;
    t.channel_count = 12;
    t.sample_count = static_cast<std::uint8_t>(max_samples_per_frame(12));
    QCOMPARE(t.sample_count, std::uint8_t{21});
    for (std::size_t k = 0; k < 12 * 21; ++k) t.values[k] = std::sin(static_cast<float>(k)) * 100.0f;
    t.values[5] = std::numeric_limits<float>::quiet_NaN();  // passes unchanged, bit for bit
    t.values[6] = -std::numeric_limits<float>::infinity();
    QCOMPARE(encode(t).size(), kMaxFrameSize);
    check_round_trip(t);
    Telemetry back;
    QVERIFY(round_trip(t, back));
    QCOMPARE(back.value(20, 11), t.values[20 * 12 + 11]);
  }

  // docs/protocol.md, "Example frames": every byte as documented.
  void documentedExampleFrames() {
    QCOMPARE(encode(Heartbeat{1}),
             (Bytes{0xA5, 0x5A, 0x02, 0x04, 0x00, 0xD7, 0x01, 0x00, 0x00, 0x00, 0xC8, 0xF7, 0x52, 0x18}));
    QCOMPARE(encode(Stop{}), (Bytes{0xA5, 0x5A, 0x23, 0x00, 0x00, 0xAB, 0xE8, 0xC8, 0xA2, 0xC6}));
    QCOMPARE(encode(ParamWrite{{ParamTable::controller_gains, 2}, 9.0}),
             (Bytes{0xA5, 0x5A, 0x11, 0x0B, 0x00, 0x0B, 0x00, 0x02, 0x00, 0x00, 0x00,
                    0x00, 0x00, 0x00, 0x00, 0x22, 0x40, 0xF5, 0x93, 0xE8, 0x50}));
    QCOMPARE(encode(ParamValue{{ParamTable::controller_gains, 2}, ParamStatus::above_max, 8.0}),
             (Bytes{0xA5, 0x5A, 0x12, 0x0C, 0x00, 0xDD, 0x00, 0x02, 0x00, 0x05, 0x00,
                    0x00, 0x00, 0x00, 0x00, 0x00, 0x20, 0x40, 0x7F, 0xB3, 0x2C, 0x44}));
    QCOMPARE(encode(example_hello()),
             (Bytes{0xA5, 0x5A, 0x01, 0x18, 0x00, 0xC1, 0x03, 0x00, 0x01, 0x78, 0x56, 0x34,
                    0x12, 0x10, 0x27, 0x00, 0x00, 0x00, 0x04, 0x0A, 0x73, 0x6D, 0x63, 0x2D,
                    0x74, 0x61, 0x72, 0x67, 0x65, 0x74, 0xDC, 0x65, 0xE5, 0x33}));
    QCOMPARE(encode(StartRun{1, 0, 0, RunMode::pil}),
             (Bytes{0xA5, 0x5A, 0x22, 0x08, 0x00, 0x68, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x57,
                    0xDA, 0x1F, 0xEF}));
    QCOMPARE(encode(PilSensors{0, 1.0f, -0.5f, 0.25f, 0.0f, 300.0f}),
             (Bytes{0xA5, 0x5A, 0x24, 0x18, 0x00, 0x42, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
                    0x80, 0x3F, 0x00, 0x00, 0x00, 0xBF, 0x00, 0x00, 0x80, 0x3E, 0x00, 0x00,
                    0x00, 0x00, 0x00, 0x00, 0x96, 0x43, 0x1B, 0xD1, 0x6E, 0xEB}));
    QCOMPARE(encode(Status{TargetState::faulted, FaultCode::heartbeat_timeout, 0, CommandResult::ok,
                           ControllerKind::hosm, 123456}),
             (Bytes{0xA5, 0x5A, 0x30, 0x0D, 0x00, 0x5D, 0x02, 0x01, 0x00, 0x00, 0x00, 0x40,
                    0xE2, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x9A, 0x6E, 0xCE, 0x24}));
    QCOMPARE(
        encode(example_header()),
        (Bytes{0xA5, 0x5A, 0x40, 0x23, 0x00, 0x42, 0x02, 0x09, 0x74, 0x68, 0x65, 0x74, 0x61, 0x5F, 0x65,
               0x72, 0x72, 0x03, 0x72, 0x61, 0x64, 0x00, 0x00, 0x80, 0x3F, 0x09, 0x69, 0x5F, 0x71, 0x73,
               0x65, 0x5F, 0x72, 0x65, 0x66, 0x01, 0x41, 0x00, 0x00, 0x00, 0x3F, 0x92, 0x1C, 0xB0, 0xE6}));
    QCOMPARE(encode(example_telemetry()),
             (Bytes{0xA5, 0x5A, 0x41, 0x20, 0x00, 0x16, 0x07, 0x00, 0x00, 0x00, 0xE8, 0x03, 0x00, 0x00,
                    0x00, 0x00, 0x00, 0x00, 0x02, 0x00, 0x02, 0x02, 0x00, 0x00, 0x80, 0x3F, 0x00, 0x00,
                    0x00, 0xBF, 0x00, 0x00, 0x80, 0x3E, 0x00, 0x00, 0x00, 0x40, 0x97, 0x0A, 0xB2, 0xBD}));
    QCOMPARE(
        encode(example_run_end()),
        (Bytes{0xA5, 0x5A, 0x32, 0x24, 0x00, 0x98, 0x01, 0x00, 0x00, 0x00, 0xE8, 0x03, 0x00, 0x00, 0x00, 0x00,
               0x00, 0x00, 0xF7, 0x2A, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x00, 0x10, 0x27, 0x00, 0x00,
               0x00, 0x00, 0x00, 0x00, 0xDD, 0x01, 0x00, 0x00, 0x00, 0x00, 0x80, 0x70, 0x70, 0xCB}));
    QCOMPARE(
        encode(RunEnd{2, 20000, 20040, 4, 11, 2, TargetState::faulted, FaultCode::heartbeat_timeout}),
        (Bytes{0xA5, 0x5A, 0x32, 0x24, 0x00, 0x98, 0x02, 0x00, 0x00, 0x00, 0x20, 0x4E, 0x00, 0x00, 0x00, 0x00,
               0x00, 0x00, 0x48, 0x4E, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x04, 0x00, 0x0B, 0x00, 0x00, 0x00,
               0x00, 0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x02, 0x01, 0x1A, 0xF5, 0xBD, 0xEE}));
    QCOMPARE(QString::fromLatin1(message_name(0x32)), QStringLiteral("RUN_END"));
  }

  void runEndCountsMustAgree() {
    // Refused by the encoder and, as bytes, by the decoder: a RUN_END the host could not count with.
    const RunEnd good = example_run_end();
    Bytes p = payload_of(good);
    const auto refused = [](const RunEnd& m) {
      if (!encode(m).empty()) return false;
      // The same fields written raw (as a broken target would): malformed.
      Bytes raw(36);
      Writer w(raw);
      w.u32(m.run);
      w.u64(m.first_tick);
      w.u64(m.last_tick);
      w.u16(m.decimation);
      w.u64(m.samples);
      w.u32(m.frames);
      w.u8(static_cast<std::uint8_t>(m.state));
      w.u8(static_cast<std::uint8_t>(m.fault));
      return w.ok() && decode_payload<RunEnd>(raw) == DecodeStatus::malformed;
    };
    RunEnd m = good;
    m.state = TargetState::running;
    QVERIFY(refused(m));
    m = good;
    m.fault = FaultCode::overcurrent;  // idle with a fault
    QVERIFY(refused(m));
    m = good;
    m.state = TargetState::faulted;  // faulted without one
    QVERIFY(refused(m));
    m = good;
    m.decimation = 0;
    QVERIFY(refused(m));
    m = good;
    m.last_tick += 1;  // not first + (samples - 1) * decimation
    QVERIFY(refused(m));
    m = good;
    m.frames = 0;  // samples in no frame
    QVERIFY(refused(m));
    m = good;
    m.frames = 10001;  // more frames than samples
    QVERIFY(refused(m));
    m = RunEnd{3, 77, 78, 1, 0, 0, TargetState::idle, FaultCode::none};  // no sample, yet a last tick
    QVERIFY(refused(m));
    p[34] = 3;  // the state byte (offset 34) out of range
    QCOMPARE(decode_payload<RunEnd>(p), DecodeStatus::malformed);
  }

  void documentedFramesDecode() {
    // The same bytes, received: decoded into the documented fields.
    const Bytes hello{0xA5, 0x5A, 0x01, 0x18, 0x00, 0xC1, 0x01, 0x00, 0x01, 0x78, 0x56, 0x34,
                      0x12, 0x10, 0x27, 0x00, 0x00, 0x00, 0x04, 0x0A, 0x73, 0x6D, 0x63, 0x2D,
                      0x74, 0x61, 0x72, 0x67, 0x65, 0x74, 0x31, 0x96, 0x96, 0x42};
    FrameDecoder d;
    Hello h;
    DecodeStatus st = DecodeStatus::malformed;
    d.feed(hello, [&](const Frame& f) { st = decode_message(f, h); });
    QCOMPARE(st, DecodeStatus::ok);
    QCOMPARE(h.schema_hash, 0x12345678u);
    QCOMPARE(h.tick_Hz, 10000u);
    QCOMPARE(h.role, Role::target);
    QCOMPARE(QString::fromLatin1(h.firmware_id.c_str()), QString("smc-target"));
    const Bytes tele{0xA5, 0x5A, 0x41, 0x20, 0x00, 0x16, 0x07, 0x00, 0x00, 0x00, 0xE8, 0x03, 0x00, 0x00,
                     0x00, 0x00, 0x00, 0x00, 0x02, 0x00, 0x02, 0x02, 0x00, 0x00, 0x80, 0x3F, 0x00, 0x00,
                     0x00, 0xBF, 0x00, 0x00, 0x80, 0x3E, 0x00, 0x00, 0x00, 0x40, 0x97, 0x0A, 0xB2, 0xBD};
    Telemetry t;
    d.feed(tele, [&](const Frame& f) { st = decode_message(f, t); });
    QCOMPARE(st, DecodeStatus::ok);
    QCOMPARE(t.sequence, 7u);
    QCOMPARE(t.tick, std::uint64_t{1000});
    QCOMPARE(t.value(1, 0), 0.25f);
    QCOMPARE(t.value(0, 1), -0.5f);
    QCOMPARE(t.value(1, 1), 2.0f);
  }

  void captureMessages() {
    CaptureArm a;
    a.channel = 4;
    a.level = -0.25f;
    a.edge = CaptureEdge::either;
    a.mode = CaptureMode::automatic;
    a.pre_samples = 100;
    a.post_samples = 400;
    a.auto_ticks = 5000;
    check_round_trip(a);
    check_exact_length(a);
    QCOMPARE(payload_of(a).size(), std::size_t{15});
    check_round_trip(CaptureCommand{CaptureAction::force});
    check_exact_length(CaptureCommand{CaptureAction::query});
    QCOMPARE(decode_payload<CaptureCommand>({3}), DecodeStatus::malformed);  // no action 3
    CaptureStatus st;
    st.answers = 0x27;
    st.state = CaptureState::transferring;
    st.cause = CaptureCause::timeout;
    st.capture = 7;
    st.capacity_samples = 8192;
    st.trigger_tick = 0x0102030405060708ull;
    st.sent_samples = 40;
    check_round_trip(st);
    check_exact_length(st);
    Bytes p = payload_of(st);
    p[2] = 4;  // state: no such
    QCOMPARE(decode_payload<CaptureStatus>(p), DecodeStatus::malformed);
    CaptureData d;
    d.capture = 2;
    d.trigger_tick = 1000;
    d.pre_samples = 10;
    d.total_samples = 30;
    d.offset = 20;
    d.cause = CaptureCause::level;
    d.channel_count = 12;
    d.sample_count = 10;
    for (std::size_t i = 0; i < 120; ++i) d.values[i] = static_cast<float>(i) - 0.5f;
    check_round_trip(d);
    check_exact_length(d);
    QCOMPARE(payload_of(d).size(), kCaptureDataFixedBytes + 480);
    QCOMPARE(max_capture_samples_per_frame(12), std::size_t{20});
    d.sample_count = 20;
    QCOMPARE(encode(d), Bytes{});  // offset + samples beyond total
    d.sample_count = 10;
    d.pre_samples = 30;
    QCOMPARE(encode(d), Bytes{});  // the trigger sample beyond the capture
    d.pre_samples = 10;
    d.offset = 0;
    d.sample_count = 21;  // 252 values > 250
    d.total_samples = 30;
    QCOMPARE(encode(d), Bytes{});
  }

  void exactPayloadLengths() {
    check_exact_length(example_hello());
    check_exact_length(Heartbeat{3});
    check_exact_length(ParamRead{{ParamTable::drive, 1}});
    check_exact_length(ParamWrite{{ParamTable::drive, 1}, 2.0});
    check_exact_length(ParamValue{{ParamTable::drive, 1}, ParamStatus::ok, 2.0});
    check_exact_length(SelectController{ControllerKind::sgn});
    check_exact_length(SetReference{});
    check_exact_length(StartRun{});
    check_exact_length(Stop{});
    check_exact_length(PilSensors{});
    check_exact_length(PilCommand{});
    check_exact_length(GetStats{});
    check_exact_length(TargetStats{});
    check_exact_length(Status{});
    check_exact_length(example_run_end());
    check_exact_length(example_header());
    check_exact_length(example_telemetry());
  }

  // The dispatch of the interface description: every byte that is a message type visits exactly its
  // struct, every other byte none, and the target accepts exactly the H->T and two-way types.
  void dispatchCoversEveryType() {
    int visited = 0;
    for (int b = 0; b < 256; ++b) {
      const auto type = static_cast<std::uint8_t>(b);
      int calls = 0;
      bool right_type = false;
      bool to_target = false;
      const bool known = visit_message(type, [&](auto tag) {
        using M = typename decltype(tag)::type;
        ++calls;
        right_type = static_cast<std::uint8_t>(M::kType) == type;
        to_target = kTargetReceives<M>;
      });
      QCOMPARE(known, QByteArray(message_name(type)) != "?");
      QCOMPARE(calls, known ? 1 : 0);
      if (!known) continue;
      ++visited;
      QVERIFY2(right_type, message_name(type));
      const bool documented_h_to_t =  // docs/protocol.md, "Order of checks", 1.
          type <= 0x02 || type == 0x04 || type == 0x10 || type == 0x11 || (type >= 0x20 && type <= 0x28);
      QCOMPARE(to_target, documented_h_to_t);
    }
    QCOMPARE(visited, static_cast<int>(kMessageCount));
    QCOMPARE(kMessageCount, std::size_t{25});
  }

  void malformedPayloadsAreRefused() {
    // One past the registry's last controller is refused, the last one taken.
    constexpr auto n = static_cast<std::uint8_t>(smc::control::kControllerCount);
    QCOMPARE(decode_payload<SelectController>({n}), DecodeStatus::malformed);
    QCOMPARE(decode_payload<SelectController>({static_cast<std::uint8_t>(n - 1)}), DecodeStatus::ok);
    QCOMPARE(decode_payload<StartRun>({0, 0, 0, 0, 0, 0, 0, 0}), DecodeStatus::malformed);  // decimation 0
    QCOMPARE(decode_payload<StartRun>({1, 0, 0, 0, 0, 0, 0, 1}), DecodeStatus::ok);         // PIL
    QCOMPARE(decode_payload<StartRun>({1, 0, 0, 0, 0, 0, 0, 2}), DecodeStatus::malformed);  // no mode 2
    QCOMPARE(decode_payload<StartRun>({1, 0, 0, 0, 0, 0, 0}), DecodeStatus::malformed);     // version 1's
    Bytes pil = payload_of(PilCommand{});
    pil.back() = 0x10;  // an undefined flag
    QCOMPARE(decode_payload<PilCommand>(pil), DecodeStatus::malformed);
    QVERIFY(encode(PilCommand{0, 0, 0, 0, 0, 0, 0, 0, 0, 0x80}).empty());
    Bytes status = payload_of(Status{});
    status[0] = 3;  // state
    QCOMPARE(decode_payload<Status>(status), DecodeStatus::malformed);
    status = payload_of(Status{});
    status[1] = kFaultCodeCount;
    QCOMPARE(decode_payload<Status>(status), DecodeStatus::malformed);
    Bytes pv = payload_of(ParamValue{});
    pv[3] = kParamStatusCount;
    QCOMPARE(decode_payload<ParamValue>(pv), DecodeStatus::malformed);
    pv[3] = 8;  // read_only, the last code
    QCOMPARE(kParamStatusCount, std::uint8_t{9});
    QCOMPARE(decode_payload<ParamValue>(pv), DecodeStatus::ok);
    ParamValue read_only{};
    QCOMPARE(decode_message(Frame{static_cast<std::uint8_t>(ParamValue::kType), pv}, read_only),
             DecodeStatus::ok);
    QCOMPARE(read_only.status, ParamStatus::read_only);
    QCOMPARE(QByteArray(describe(ParamStatus::read_only)), QByteArray("is fixed by the target"));
    Bytes hello = payload_of(example_hello());
    hello[2] = 2;  // role
    QCOMPARE(decode_payload<Hello>(hello), DecodeStatus::malformed);
    hello = payload_of(example_hello());
    hello[13] = 32;  // firmware id length above 31
    QCOMPARE(decode_payload<Hello>(hello), DecodeStatus::malformed);
    hello = payload_of(example_hello());
    hello[14] = 0;  // a NUL inside the identity
    QCOMPARE(decode_payload<Hello>(hello), DecodeStatus::malformed);
    Bytes ref = payload_of(SetReference{});
    ref[0] = static_cast<std::uint8_t>(ref[0] - 1);  // a different table size
    QCOMPARE(decode_payload<SetReference>(ref), DecodeStatus::malformed);
    Bytes hdr = payload_of(example_header());
    hdr[0] = 0;
    QCOMPARE(decode_payload<TelemetryHeader>(hdr), DecodeStatus::malformed);
    hdr = payload_of(example_header());
    hdr[1] = 0;  // empty channel name
    QCOMPARE(decode_payload<TelemetryHeader>(hdr), DecodeStatus::malformed);
    hdr = payload_of(example_header());
    hdr[18] = 0x7F;  // scale of channel 0 becomes 0x7F800000... = +inf
    hdr[17] = 0x80;
    hdr[16] = 0x00;
    hdr[15] = 0x00;
    QCOMPARE(decode_payload<TelemetryHeader>(hdr), DecodeStatus::malformed);
    Bytes tele = payload_of(example_telemetry());
    tele[15] = 3;  // 3 samples announced, 2 sent
    QCOMPARE(decode_payload<Telemetry>(tele), DecodeStatus::malformed);
    tele = payload_of(example_telemetry());
    tele[14] = 0;  // no channels
    QCOMPARE(decode_payload<Telemetry>(tele), DecodeStatus::malformed);
    tele = payload_of(example_telemetry());
    tele[12] = 0;  // decimation 0
    tele[13] = 0;
    QCOMPARE(decode_payload<Telemetry>(tele), DecodeStatus::malformed);
    // The frame of another type is not decoded as this one.
    Heartbeat hb;
    QCOMPARE(decode_message(Frame{0x23, {}}, hb), DecodeStatus::wrong_type);
  }

  void invalidStructsAreNotEncoded() {
    QVERIFY(encode(SelectController{static_cast<ControllerKind>(smc::control::kControllerCount)}).empty());
    QVERIFY(encode(StartRun{0, 0, 0}).empty());
    QVERIFY(encode(ParamValue{{}, static_cast<ParamStatus>(kParamStatusCount), 0.0}).empty());
    Status s;
    s.result = static_cast<CommandResult>(kCommandResultCount);
    QVERIFY(encode(s).empty());
    Hello h;
    h.role = static_cast<Role>(5);
    QVERIFY(encode(h).empty());
    TelemetryHeader th;
    QVERIFY(encode(th).empty());  // no channels
    th = example_header();
    th.channels[1].scale = 0.0f;
    QVERIFY(encode(th).empty());
    th = example_header();
    th.channel_count = kMaxChannels + 1;
    QVERIFY(encode(th).empty());
    Telemetry t = example_telemetry();
    t.sample_count = 0;
    QVERIFY(encode(t).empty());
    t = example_telemetry();
    t.channel_count = 12;
    t.sample_count = 22;  // 264 values > 252
    QVERIFY(encode(t).empty());
    t = example_telemetry();
    Bytes small(20);
    QCOMPARE(encode_message(t, small), std::size_t{0});  // out too small
  }

  void fixedStrings() {
    FixedString<7> s;
    QVERIFY(s.assign("rad/s"));
    QCOMPARE(s.size, std::uint8_t{5});
    QVERIFY(!s.assign("12345678"));  // too long: unchanged
    QCOMPARE(QString::fromLatin1(s.c_str()), QString("rad/s"));
    QVERIFY(!s.assign(std::string_view("a\0b", 3)));
    FixedString<7> t;
    QVERIFY(t.assign("rad/s/x"));
    QVERIFY(t.assign("rad/s"));  // shorter text after a longer one: == still compares the text
    QVERIFY(s == t);
  }

  void handshake() {
    Hello target = example_hello();
    target.protocol_version = kProtocolVersion;
    Hello host;
    host.schema_hash = target.schema_hash;
    QCOMPARE(check_hello(host, target), HandshakeResult::ok);
    QCOMPARE(check_hello(target, host), HandshakeResult::ok);
    Hello other = host;
    other.schema_hash ^= 1;
    QCOMPARE(check_hello(other, target), HandshakeResult::schema_mismatch);
    other = host;
    other.protocol_version = 2;  // a version-2 host cannot drive a version-3 target (no RUN_END)
    QCOMPARE(check_hello(other, target), HandshakeResult::version_mismatch);
    other.protocol_version = 3;  // nor a version-3 one a version-4 target (no ident table)
    QCOMPARE(check_hello(other, target), HandshakeResult::version_mismatch);
    QCOMPARE(check_hello(target, target), HandshakeResult::same_role);
    other = host;
    other.max_payload = 512;
    QCOMPARE(check_hello(other, target), HandshakeResult::payload_too_small);
    QCOMPARE(QString(message_name(0x41)), QString("TELEMETRY"));
    QCOMPARE(QString(message_name(0x00)), QString("?"));
  }
};

QTEST_APPLESS_MAIN(TestProtocolMessages)
#include "test_protocol_messages.moc"
