// Security of the link (docs/protocol.md, "Authentication", "Threat model"): the documented
// AUTH_* / CLEAR_FAULT frames and HMAC transcript byte for byte (computed independently with Python's
// hmac module), and the target session's rules: no control without an authenticated session when
// required, a wrong key and a replayed response refused, STOP always wins, a fault latched until
// CLEAR_FAULT. The crypto is the real one (hardware/key_auth.h, libsodium).
#include <array>

#include "hardware/key_auth.h"
#include "hardware/protocol/auth.h"
#include "target_rig.h"
#include "tests/support/encode_frame.h"

using smc::hardware::is_loopback_address;
using smc::hardware::KeyAuth;

namespace {

using smc::test::Bytes;
using smc::test::encode;

template <std::size_t N>
std::array<std::uint8_t, N> counting(std::uint8_t from) {
  std::array<std::uint8_t, N> a{};
  for (std::size_t i = 0; i < N; ++i) a[i] = static_cast<std::uint8_t>(from + i);
  return a;
}

// docs/protocol.md's examples 5 and 12 are version-3 HELLOs (the layout is version 4's too).
Hello doc_target_hello() {
  Hello h;
  h.protocol_version = 3;
  h.role = Role::target;
  h.schema_hash = 0x12345678;
  h.tick_Hz = 10000;
  h.firmware_id.assign("smc-target");
  return h;
}

Hello doc_host_hello() {
  Hello h;
  h.protocol_version = 3;
  h.role = Role::host;
  h.schema_hash = 0x12345678;
  h.firmware_id.assign("smc-workbench");
  return h;
}

void set_key(KeyAuth& k, std::uint8_t fill) {
  std::array<std::uint8_t, 32> key{};
  key.fill(fill);
  QVERIFY(k.set_key(key.data(), key.size()));
}

// A rig whose target has `target_key` (0: none) and the given auth_required.
struct AuthRig {
  KeyAuth target_key;
  FakeBackend backend;
  LoopbackSink sink;
  TargetConfig config;
  std::unique_ptr<TargetSession> session;
  Hello sent{};

  AuthRig(std::uint8_t key_fill, bool required) {
    if (key_fill != 0) set_key(target_key, key_fill);
    config = test_config();
    config.auth = &target_key;
    config.auth_required = required;
    session = std::make_unique<TargetSession>(config, backend, sink, ParamSet{}, ControllerKind::hosm);
  }
  template <typename M>
  void send(const M& m) {
    Bytes f = encode(m);
    session->on_bytes(f, 0);
  }
  // HELLO; returns the target's HELLO and challenge.
  AuthChallenge hello(Hello& target) {
    sent = host_hello();
    send(sent);
    AuthChallenge c;
    TelemetryHeader th;
    if (!sink.next(target) || !sink.next(th) || !sink.next(c)) c.flags = 0xFF;
    return c;
  }
  // A response computed with `host_key` to challenge `c`.
  AuthResponse response(const KeyAuth& host_key, const AuthChallenge& c, const Hello& target) {
    AuthResponse r;
    r.host_nonce = counting<kNonceBytes>(0x80);
    auth_mac(host_key, AuthProver::host, c.nonce, r.host_nonce, sent, target, r.mac);
    return r;
  }
  AuthResult result() {
    AuthResult r;
    r.verdict = AuthVerdict::no_key;
    if (!sink.next(r)) r.verdict = static_cast<AuthVerdict>(0xEE);
    return r;
  }
};

}  // namespace

class TestTargetAuth : public QObject {
  Q_OBJECT
 private slots:
  void documentedFrames() {
    AuthChallenge c;
    c.flags = static_cast<std::uint8_t>(kAuthKey | kAuthRequired);
    c.nonce = counting<kNonceBytes>(0x00);
    QCOMPARE(encode(c),
             (Bytes{0xA5, 0x5A, 0x03, 0x21, 0x00, 0x53, 0x03, 0x00, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07,
                    0x08, 0x09, 0x0A, 0x0B, 0x0C, 0x0D, 0x0E, 0x0F, 0x10, 0x11, 0x12, 0x13, 0x14, 0x15, 0x16,
                    0x17, 0x18, 0x19, 0x1A, 0x1B, 0x1C, 0x1D, 0x1E, 0x1F, 0x08, 0xC5, 0xCA, 0xB0}));
    // The MACs of the documented handshake: key 32 x 0x4B, nonce_T 00..1F, nonce_H 20..3F.
    KeyAuth key;
    set_key(key, 0x4B);
    const Nonce nt = counting<kNonceBytes>(0x00), nh = counting<kNonceBytes>(0x20);
    std::array<std::uint8_t, kAuthTranscriptMax> t{};
    const std::size_t n = auth_transcript(AuthProver::host, nt, nh, doc_host_hello(), doc_target_hello(), t);
    QCOMPARE(n, std::size_t{133});
    QCOMPARE(Bytes(t.begin(), t.begin() + 16),
             (Bytes{'s', 'm', 'c', '-', 'a', 'u', 't', 'h', ' ', 'v', '3', ' ', 'h', 'o', 's', 't'}));
    QCOMPARE(t[80], std::uint8_t{27});   // the host HELLO's length ...
    QCOMPARE(t[108], std::uint8_t{24});  // ... and the target's
    AuthResponse resp;
    resp.host_nonce = nh;
    auth_mac(key, AuthProver::host, nt, nh, doc_host_hello(), doc_target_hello(), resp.mac);
    QCOMPARE(encode(resp),
             (Bytes{0xA5, 0x5A, 0x04, 0x40, 0x00, 0xA5, 0x20, 0x21, 0x22, 0x23, 0x24, 0x25, 0x26, 0x27, 0x28,
                    0x29, 0x2A, 0x2B, 0x2C, 0x2D, 0x2E, 0x2F, 0x30, 0x31, 0x32, 0x33, 0x34, 0x35, 0x36, 0x37,
                    0x38, 0x39, 0x3A, 0x3B, 0x3C, 0x3D, 0x3E, 0x3F, 0x34, 0x13, 0x78, 0x97, 0x07, 0x50, 0x52,
                    0xF8, 0x2E, 0x42, 0x5D, 0x71, 0xB0, 0xBC, 0x20, 0x0F, 0xFD, 0x83, 0x69, 0xD5, 0xE9, 0xE2,
                    0xF5, 0x2F, 0x66, 0xA5, 0xDA, 0x94, 0xEE, 0x8A, 0x43, 0xA2, 0xA6, 0x7C, 0x76, 0x3C}));
    AuthResult res;
    auth_mac(key, AuthProver::target, nt, nh, doc_host_hello(), doc_target_hello(), res.mac);
    QCOMPARE(encode(res),
             (Bytes{0xA5, 0x5A, 0x05, 0x21, 0x00, 0x2E, 0x00, 0xC5, 0xE3, 0xCD, 0x88, 0x2A, 0x8D, 0x73, 0xC9,
                    0x80, 0xD1, 0x49, 0x4D, 0x21, 0x9F, 0x45, 0x57, 0x16, 0xAC, 0x56, 0x4E, 0x8F, 0xE7, 0xE0,
                    0x7A, 0xCC, 0x56, 0x2D, 0xAC, 0x92, 0x00, 0x1F, 0x24, 0x65, 0x6E, 0xB0, 0x09}));
    QCOMPARE(encode(ClearFault{}), (Bytes{0xA5, 0x5A, 0x26, 0x00, 0x00, 0x6B, 0x67, 0x75, 0x48, 0xA3}));
    // Malformed: unknown flag bits, an unknown verdict, short payloads.
    AuthChallenge bad = c;
    bad.flags = 0x04;
    QVERIFY(encode(bad).empty());
    AuthResult back;
    Bytes p(1 + kMacBytes, 0);
    p[0] = kAuthVerdictCount;
    QCOMPARE(decode_message(Frame{0x05, p}, back), DecodeStatus::malformed);
    p.resize(kMacBytes);
    p[0] = 0;
    QCOMPARE(decode_message(Frame{0x05, p}, back), DecodeStatus::malformed);
  }

  void loopbackDecision() {
    QVERIFY(is_loopback_address("127.0.0.1"));
    QVERIFY(is_loopback_address("127.1.2.3"));
    QVERIFY(is_loopback_address("::1"));
    QVERIFY(is_loopback_address("localhost"));
    QVERIFY(!is_loopback_address("0.0.0.0"));
    QVERIFY(!is_loopback_address("::"));
    QVERIFY(!is_loopback_address("192.168.1.10"));
    QVERIFY(!is_loopback_address("example.org"));
  }

  void noKeyBeyondLoopbackRefusesControl() {
    AuthRig r(0, true);
    Hello th;
    const AuthChallenge c = r.hello(th);
    QCOMPARE(c.flags, std::uint8_t{kAuthRequired});
    QVERIFY(r.session->handshaken());
    QVERIFY(!r.session->authenticated());
    for (const std::uint8_t type : {std::uint8_t{0x10}, std::uint8_t{0x11}, std::uint8_t{0x20},
                                    std::uint8_t{0x22}, std::uint8_t{0x25}, std::uint8_t{0x26}}) {
      Bytes f(kMaxFrameSize);
      const Bytes payload = type == 0x10   ? Bytes{0, 0, 0}
                            : type == 0x11 ? Bytes{0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}
                            : type == 0x20 ? Bytes{0}
                            : type == 0x22 ? Bytes{1, 0, 0, 0, 0, 0, 0, 0}
                                           : Bytes{};
      f.resize(encode_frame(type, payload, f));
      r.session->on_bytes(f, 0);
      const Status s = r.sink.status();
      QCOMPARE(s.answers, type);
      QCOMPARE(s.result, CommandResult::unauthenticated);
    }
    QCOMPARE(r.backend.begins, 0);
    QCOMPARE(r.session->counters().unauthenticated, std::uint64_t{6});
    r.send(Heartbeat{7});  // liveness is not control
    Heartbeat hb;
    QVERIFY(r.sink.next(hb));
    r.send(AuthResponse{});
    QCOMPARE(r.result().verdict, AuthVerdict::no_key);
  }

  void rightKeyAuthenticatesBothWays() {
    AuthRig r(0x4B, true);
    Hello th;
    const AuthChallenge c = r.hello(th);
    QCOMPARE(c.flags, std::uint8_t(kAuthKey | kAuthRequired));
    QVERIFY(c.nonce != Nonce{});
    QVERIFY(!r.session->handshake_complete());
    KeyAuth host;
    set_key(host, 0x4B);
    const AuthResponse resp = r.response(host, c, th);
    r.send(resp);
    const AuthResult res = r.result();
    QCOMPARE(res.verdict, AuthVerdict::ok);
    Mac expected{};  // the target proves the key back, bound to our nonce
    auth_mac(host, AuthProver::target, c.nonce, resp.host_nonce, r.sent, th, expected);
    QVERIFY(res.mac == expected);
    QVERIFY(r.session->authenticated());
    QVERIFY(r.session->handshake_complete());
    r.send(StartRun{});
    const Status s = r.sink.status();
    QCOMPARE(s.result, CommandResult::ok);
    QCOMPARE(s.state, TargetState::running);
  }

  void wrongKeyIsRefused() {
    AuthRig r(0x4B, true);
    Hello th;
    const AuthChallenge c = r.hello(th);
    KeyAuth other;
    set_key(other, 0x4C);
    r.send(r.response(other, c, th));
    const AuthResult res = r.result();
    QCOMPARE(res.verdict, AuthVerdict::refused);
    QVERIFY(res.mac == Mac{});  // nothing computed with the key is given away
    QVERIFY(!r.session->authenticated());
    r.send(StartRun{});
    QCOMPARE(r.sink.status().result, CommandResult::unauthenticated);
    // The right key now: the challenge was used up by the wrong answer.
    KeyAuth right;
    set_key(right, 0x4B);
    r.send(r.response(right, c, th));
    QCOMPARE(r.result().verdict, AuthVerdict::no_challenge);
    QCOMPARE(r.session->counters().auth_refused, std::uint64_t{2});
  }

  void replayedHandshakeIsRefused() {
    AuthRig r(0x4B, true);
    KeyAuth host;
    set_key(host, 0x4B);
    Hello th;
    const AuthChallenge c1 = r.hello(th);
    const AuthResponse recorded = r.response(host, c1, th);
    r.send(recorded);
    QCOMPARE(r.result().verdict, AuthVerdict::ok);
    // The same response again in the same session: no unused challenge.
    r.send(recorded);
    QCOMPARE(r.result().verdict, AuthVerdict::no_challenge);
    // An eavesdropper reconnects and replays the recorded HELLO and response: a new nonce_T.
    r.session->on_link_lost();
    const AuthChallenge c2 = r.hello(th);
    QVERIFY(c2.nonce != c1.nonce);
    r.send(recorded);
    QCOMPARE(r.result().verdict, AuthVerdict::refused);
    QVERIFY(!r.session->authenticated());
    r.send(StartRun{});
    QCOMPARE(r.sink.status().result, CommandResult::unauthenticated);
  }

  void repeatedHelloKeepsTheUnansweredChallenge() {
    // A host that repeats HELLO before the answers arrive answers the first challenge it sees; the
    // second HELLO must not have voided it. Once answered, a HELLO gets a new nonce.
    AuthRig r(0x4B, true);
    KeyAuth host;
    set_key(host, 0x4B);
    Hello th;
    const AuthChallenge c1 = r.hello(th);
    const AuthChallenge c2 = r.hello(th);
    QVERIFY(c1.nonce == c2.nonce);
    r.send(r.response(host, c1, th));
    QCOMPARE(r.result().verdict, AuthVerdict::ok);
    const AuthChallenge c3 = r.hello(th);
    QVERIFY(c3.nonce != c1.nonce);
    QVERIFY(!r.session->authenticated());  // a HELLO starts over
  }

  void noKeyOnLoopbackRunsAsBefore() {
    // A target without a key on loopback (or a serial line) runs without authentication, as before.
    AuthRig open(0, false);
    Hello th;
    QCOMPARE(open.hello(th).flags, std::uint8_t{0});
    QVERIFY(open.session->handshake_complete());
    open.send(StartRun{});
    QCOMPARE(open.sink.status().result, CommandResult::ok);
  }

  void stopAlwaysWins() {
    AuthRig r(0x4B, true);
    KeyAuth host;
    set_key(host, 0x4B);
    Hello th;
    const AuthChallenge c = r.hello(th);
    r.send(r.response(host, c, th));
    QCOMPARE(r.result().verdict, AuthVerdict::ok);
    r.send(StartRun{});
    QCOMPARE(r.sink.status().state, TargetState::running);
    // A HELLO with another schema: no handshake, no authentication - and STOP still stops the run.
    r.send(host_hello(schema_hash() ^ 1));
    r.sink.frames.clear();
    QVERIFY(!r.session->handshaken());
    r.send(Stop{});
    Status end = r.sink.status();  // the unsolicited end of the run, its RUN_END, then STOP's answer
    QCOMPARE(end.answers, std::uint8_t{0});
    QCOMPARE(end.state, TargetState::idle);
    RunEnd run_end;
    QVERIFY(r.sink.next(run_end));
    QCOMPARE(run_end.state, TargetState::idle);
    const Status s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x23});
    QCOMPARE(s.result, CommandResult::ok);
    QCOMPARE(r.backend.ends, 1);
    QCOMPARE(r.session->state(), TargetState::idle);
  }

  void faultLatchesUntilClearFault() {
    Rig r;
    r.handshake();
    r.backend.end_after = 5;
    r.backend.end_fault = FaultCode::overcurrent;
    QVERIFY(r.start(1, 1));
    r.ticks(10);
    QCOMPARE(r.session.state(), TargetState::faulted);
    QCOMPARE(r.session.fault(), FaultCode::overcurrent);
    r.sink.frames.clear();
    r.send(Stop{});  // stops nothing, acknowledges nothing
    Status s = r.sink.status();
    QCOMPARE(s.result, CommandResult::ok);
    QCOMPARE(s.state, TargetState::faulted);
    QCOMPARE(s.fault, FaultCode::overcurrent);
    r.send(StartRun{});
    QCOMPARE(r.sink.status().result, CommandResult::faulted);
    r.session.on_link_lost();  // a reconnect does not clear it either
    r.handshake();
    QCOMPARE(r.session.state(), TargetState::faulted);
    r.send(ClearFault{});
    s = r.sink.status();
    QCOMPARE(s.answers, std::uint8_t{0x26});
    QCOMPARE(s.result, CommandResult::ok);
    QCOMPARE(s.state, TargetState::idle);
    QCOMPARE(s.fault, FaultCode::none);
    r.backend.end_after = 0;
    QVERIFY(r.start(1, 1));
  }
};

QTEST_APPLESS_MAIN(TestTargetAuth)
#include "test_target_auth.moc"
