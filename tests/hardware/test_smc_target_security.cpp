// Security of smc-target as a process (docs/protocol.md, "Threat model"): a silent TCP connection is
// closed after the handshake timeout so the next client is served, an idle one after the idle
// timeout; beyond loopback without a key every control command is refused (and a warning printed);
// with --key-file a wrong key is refused, the right one runs, a key file readable by others is
// refused, and the key is never printed; gains that demand more than the hard current limit are
// clamped in the run's telemetry.
#include <ifaddrs.h>
#include <sys/stat.h>

#include <QTemporaryDir>
#include <fstream>

#include "hardware/key_auth.h"
#include "hardware/protocol/auth.h"
#include "smc_target_client.h"

using namespace smc_target_test;
using smc::hardware::KeyAuth;

namespace {

constexpr const char* kKeyHex = "4b4b4b4b4b4b4b4b4b4b4b4b4b4b4b4b4b4b4b4b4b4b4b4b4b4b4b4b4b4b4b4b";

int connect_to(const std::string& address, int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1 ||
      ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// An IPv4 address of this machine other than loopback ("" if none).
std::string own_address() {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return {};
  std::string found;
  for (ifaddrs* i = list; i != nullptr && found.empty(); i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET) continue;
    const auto* sin = reinterpret_cast<const sockaddr_in*>(i->ifa_addr);
    if ((ntohl(sin->sin_addr.s_addr) >> 24) == 127) continue;
    char text[INET_ADDRSTRLEN] = {};
    if (::inet_ntop(AF_INET, &sin->sin_addr, text, sizeof text)) found = text;
  }
  freeifaddrs(list);
  return found;
}

// HELLO until the HELLO, TELEMETRY_HEADER and AUTH_CHALLENGE are back, for up to `ms`.
bool handshake_within(Client& c, Hello& theirs, AuthChallenge& challenge, Hello& mine, long ms) {
  mine = Hello{};
  mine.role = Role::host;
  mine.schema_hash = schema_hash();
  mine.firmware_id.assign("test security");
  const auto t0 = Clock::now();
  while (ms_since(t0) < ms) {
    c.frames.clear();
    if (!c.send(mine)) return false;
    TelemetryHeader th;
    if (c.wait_for(theirs, 300) && c.wait_for(th, 300) && c.wait_for(challenge, 300)) return true;
  }
  return false;
}

QString write_key(const QTemporaryDir& dir, const char* hex, mode_t mode) {
  const QString path = dir.filePath("link.key");
  std::ofstream(path.toStdString()) << hex << "\n";
  ::chmod(path.toLocal8Bit().constData(), mode);
  return path;
}

}  // namespace

class TestSmcTargetSecurity : public QObject {
  Q_OBJECT
 private slots:
  void silentClientDoesNotLockOthersOut() {
    TargetProcess p;
    const QString where = p.start({"--tcp", "0"});  // the default handshake timeout, 2 s
    QVERIFY2(!where.isEmpty(), qPrintable(p.err));
    Client silent(Client::connect_tcp(p.port(where)));
    QVERIFY(silent.fd_ >= 0);
    QThread::msleep(100);  // accepted first
    Client second(Client::connect_tcp(p.port(where)));
    QVERIFY(second.fd_ >= 0);
    Hello theirs, mine;
    AuthChallenge ch;
    const auto t0 = Clock::now();
    // Without the timeout the silent client holds the target for ever; 15 s allows for a loaded machine.
    QVERIFY(handshake_within(second, theirs, ch, mine, 15000));
    const long served_ms = ms_since(t0);
    QVERIFY2(served_ms >= 1500, qPrintable(QString::number(served_ms)));  // not before the timeout
    while (!silent.eof && ms_since(t0) < 15000) silent.pump(50);
    QVERIFY(silent.eof);  // closed by the target
    QCOMPARE(p.stop(), 0);
    QVERIFY2(p.err.contains("no complete handshake within 2000 ms"), qPrintable(p.err));
  }

  void idleClientIsDisconnected() {
    TargetProcess p;
    const QString where = p.start({"--tcp", "0", "--idle-timeout-ms", "300"});
    QVERIFY2(!where.isEmpty(), qPrintable(p.err));
    Client c(Client::connect_tcp(p.port(where)));
    Hello theirs, mine;
    AuthChallenge ch;
    QVERIFY(handshake_within(c, theirs, ch, mine, 5000));
    const auto t0 = Clock::now();
    while (!c.eof && ms_since(t0) < 15000) c.pump(50);
    QVERIFY(c.eof);
    QCOMPARE(p.stop(), 0);
    QVERIFY2(p.err.contains("idle: no byte for 300 ms"), qPrintable(p.err));
  }

  void beyondLoopbackWithoutKeyRefusesControl() {
    const std::string address = own_address();
    if (address.empty()) QSKIP("no non-loopback IPv4 address on this machine");
    TargetProcess p;
    const QString where = p.start({"--tcp", "0", "--bind", QString::fromStdString(address)});
    QVERIFY2(!where.isEmpty(), qPrintable(p.err));
    QVERIFY2(p.err.contains("WARNING: listening on " + QString::fromStdString(address)), qPrintable(p.err));
    Client c(connect_to(address, p.port(where)));
    QVERIFY(c.fd_ >= 0);
    Hello theirs, mine;
    AuthChallenge ch;
    QVERIFY(handshake_within(c, theirs, ch, mine, 5000));
    QCOMPARE(ch.flags, std::uint8_t{kAuthRequired});
    QVERIFY(c.send(StartRun{}));
    Status s;
    QVERIFY(c.wait_for(s, 2000));
    QCOMPARE(s.answers, std::uint8_t{0x22});
    QCOMPARE(s.result, CommandResult::unauthenticated);
    QCOMPARE(s.state, TargetState::idle);
    QVERIFY(c.send(ParamWrite{{ParamTable::controller_gains, 0}, 100.0}));
    QVERIFY(c.wait_for(s, 2000));
    QCOMPARE(s.result, CommandResult::unauthenticated);
    QVERIFY(c.send(Stop{}));  // STOP is always accepted
    QVERIFY(c.wait_for(s, 2000));
    QCOMPARE(s.result, CommandResult::ok);
    QCOMPARE(p.stop(), 0);
  }

  void keyFileRules() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString open_key = write_key(dir, kKeyHex, 0644);
    TargetProcess p;
    QVERIFY(p.start({"--tcp", "0", "--key-file", open_key}).isEmpty());
    p.proc.waitForFinished(5000);
    QCOMPARE(p.proc.exitCode(), 2);
    p.err += QString::fromUtf8(p.proc.readAllStandardError());
    QVERIFY2(p.err.contains("group or others"), qPrintable(p.err));
    QVERIFY(!p.err.contains("4b4b"));
    TargetProcess q;
    const QString short_key = write_key(dir, "4b4b4b", 0600);
    QVERIFY(q.start({"--tcp", "0", "--key-file", short_key}).isEmpty());
    q.proc.waitForFinished(5000);
    QCOMPARE(q.proc.exitCode(), 2);
  }

  void keyedTargetRefusesAWrongKeyAndRunsWithTheRightOne() {
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    TargetProcess p;
    const QString where =
        p.start({"--tcp", "0", "--speed", "4", "--key-file", write_key(dir, kKeyHex, 0600)});
    QVERIFY2(!where.isEmpty(), qPrintable(p.err));
    KeyAuth right, wrong;
    std::array<std::uint8_t, 32> k{};
    k.fill(0x4B);
    QVERIFY(right.set_key(k.data(), k.size()));
    k.fill(0x4C);
    QVERIFY(wrong.set_key(k.data(), k.size()));
    for (KeyAuth* key : {&wrong, &right}) {
      Client c(Client::connect_tcp(p.port(where)));
      Hello theirs, mine;
      AuthChallenge ch;
      QVERIFY(handshake_within(c, theirs, ch, mine, 5000));
      QCOMPARE(ch.flags, std::uint8_t(kAuthKey | kAuthRequired));
      AuthResponse r;
      key->random(r.host_nonce);
      auth_mac(*key, AuthProver::host, ch.nonce, r.host_nonce, mine, theirs, r.mac);
      QVERIFY(c.send(r));
      AuthResult res;
      QVERIFY(c.wait_for(res, 2000));
      QVERIFY(c.send(StartRun{1, 0, 50, RunMode::own_plant}));
      Status s;
      QVERIFY(c.wait_for(s, 2000));
      if (key == &wrong) {
        QCOMPARE(res.verdict, AuthVerdict::refused);
        QCOMPARE(s.result, CommandResult::unauthenticated);
      } else {
        QCOMPARE(res.verdict, AuthVerdict::ok);
        Mac expected{};
        auth_mac(right, AuthProver::target, ch.nonce, r.host_nonce, mine, theirs, expected);
        QVERIFY(res.mac == expected);
        QCOMPARE(s.result, CommandResult::ok);
      }
    }
    QCOMPARE(p.stop(), 0);
    QVERIFY(!p.err.contains("4b4b"));  // the key is never printed
    QVERIFY2(p.err.contains("1 authentications, 1 refused"), qPrintable(p.err));
  }

  void gainsAboveTheHardLimitAreClamped() {
    TcpTarget t;
    QCOMPARE(t.open({"--speed", "4", "--limit-current-A", "10", "--limit-trip-current-A", "1000"}),
             QString());
    Client& c = *t.c;
    ParamId k{}, lim{}, kind{};
    QVERIFY(find_param("sgn_k_A", k));
    QVERIFY(find_param("i_q_limit_A", lim));
    (void)kind;
    for (const ParamId id : {k, lim}) {
      QVERIFY(c.send(ParamWrite{id, 100.0}));  // the link may write 100 A ...
      ParamValue v;
      QVERIFY(c.wait_for(v, 2000));
      QCOMPARE(v.status, ParamStatus::ok);
    }
    QVERIFY(c.send(SelectController{smc::control::ControllerKind::sgn}));
    Status s;
    QVERIFY(c.wait_for(s, 2000));
    QVERIFY(c.send(StartRun{1, 0, 1000, RunMode::own_plant}));
    QVERIFY(c.wait_for(s, 2000));
    QCOMPARE(s.result, CommandResult::ok);
    // ... but the command never exceeds the 10 A the target was started with: |(i*_dse, i*_qse)| <= 10.
    float i_q_max = 0;
    long samples = 0;
    const auto t0 = Clock::now();
    for (;;) {
      QVERIFY(ms_since(t0) < 30000);
      c.send(Heartbeat{static_cast<std::uint32_t>(samples)});
      c.pump(20);
      bool ended = false;
      while (!c.frames.empty()) {
        const Captured f = std::move(c.frames.front());
        c.frames.pop_front();
        Telemetry tm;
        Status st;
        if (decode_message(Frame{f.type, f.payload}, tm) == DecodeStatus::ok) {
          for (int i = 0; i < tm.sample_count; ++i) {
            i_q_max = std::max(i_q_max, std::abs(tm.value(static_cast<std::size_t>(i), 6)));
            ++samples;
          }
        } else if (decode_message(Frame{f.type, f.payload}, st) == DecodeStatus::ok && st.answers == 0) {
          ended = true;
        }
      }
      if (ended) break;
    }
    QCOMPARE(samples, 1000L);
    const float limit = std::sqrt(100.0f - 8.8f * 8.8f);  // i*_dse 8.8 A takes its share of 10 A
    QVERIFY2(i_q_max <= limit * 1.0001f && i_q_max >= limit * 0.999f, qPrintable(QString::number(i_q_max)));
    QCOMPARE(t.p.stop(), 0);
  }
};

QTEST_GUILESS_MAIN(TestSmcTargetSecurity)
#include "test_smc_target_security.moc"
