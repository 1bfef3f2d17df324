// The firmware (hardware/firmware) booted on the emulated mps2-an386 board by scripts/qemu-target,
// driven over TCP by the plain client of smc_target_client.h: the handshake answers with the schema
// hash of the desktop build (the float firmware and smc-target are indistinguishable but for their
// identity and timing), the 12-channel TELEMETRY_HEADER of smc-target, parameter reads (float-rounded
// values), writes with read-back and refusals, heartbeat echoes (round trip measured), START_RUN
// with a reference table refused; the HardFault handler reports and exits 4; a bad option exits 2; and
// QEMU never outlives the script (killed, or its parent gone).
#include <algorithm>
#include <cmath>
#include <limits>

#include "qemu_target.h"
#include "smc_target_client.h"

using namespace smc_target_test;

namespace {

const char* const kUnits[kChannelCount] = {"rad", "rad", "rad/s", "rad/s", "rad", "rad/s",
                                           "A",   "A",   "A",     "rad/s", "V",   "V"};

// The pids of running processes named `comm` whose parent is `parent`.
QList<qint64> children_named(qint64 parent, const QString& comm) {
  QList<qint64> pids;
  for (const QString& entry : QDir(QStringLiteral("/proc")).entryList(QDir::Dirs)) {
    bool ok = false;
    const qint64 pid = entry.toLongLong(&ok);
    if (!ok) continue;
    QFile f(QStringLiteral("/proc/%1/stat").arg(pid));
    if (!f.open(QIODevice::ReadOnly)) continue;
    const QString st = QString::fromLatin1(f.readAll());
    const qsizetype open = st.indexOf('('), close = st.lastIndexOf(')');
    if (open < 0 || close < 0) continue;
    const QStringList rest = st.mid(close + 2).split(' ');
    if (st.mid(open + 1, close - open - 1) == comm && rest.size() > 1 && rest[1].toLongLong() == parent &&
        rest[0] != "Z")
      pids << pid;
  }
  return pids;
}

bool alive(qint64 pid) {
  QFile f(QStringLiteral("/proc/%1/stat").arg(pid));
  if (!f.open(QIODevice::ReadOnly)) return false;
  const QByteArray st = f.readAll();
  const qsizetype close = st.lastIndexOf(')');
  return close > 0 && close + 2 < st.size() && st[close + 2] != 'Z' && st[close + 2] != 'X';
}

bool gone_within(qint64 pid, int ms) {
  const auto t0 = Clock::now();
  while (alive(pid) && ms_since(t0) < ms) QThread::msleep(10);
  return !alive(pid);
}

// PARAM_READ of `id` until its PARAM_VALUE arrives.
bool read_param_value(Client& c, ParamId id, ParamValue& v) {
  c.frames.clear();
  return c.send(ParamRead{id}) && c.wait_for(v, 2000) && v.id == id;
}

bool write_param_value(Client& c, ParamId id, double value, ParamValue& v) {
  c.frames.clear();
  return c.send(ParamWrite{id, value}) && c.wait_for(v, 2000) && v.id == id;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

class TestFirmwareQemu : public QObject {
  Q_OBJECT
  QemuTarget target_;
  std::unique_ptr<Client> client_;

 private slots:
  void initTestCase() {
    QVERIFY2(QFile::exists(QStringLiteral(SMC_FIRMWARE_ELF)), SMC_FIRMWARE_ELF);
    const QString where = target_.start({"--stats-ms", "100"}, {"--mode", "pil"});
    QVERIFY2(!where.isEmpty(), qPrintable(target_.err));
    // The ready line comes once QEMU listens: a client connecting at once must get in.
    client_ = std::make_unique<Client>(Client::connect_tcp(where.section(':', -1).toInt()));
    QVERIFY2(client_->fd_ >= 0, qPrintable(where));
  }

  void notReadyBeforeHello() {
    Client& c = *client_;
    const auto t0 = Clock::now();
    ParamId w{};
    QVERIFY(find_param("hosm_W", w));
    QVERIFY(c.send(ParamRead{w}));
    Status s;
    QVERIFY(c.wait_for(s, 5000));  // the firmware boots when the client connects (wait=on)
    QCOMPARE(s.answers, static_cast<std::uint8_t>(MsgType::param_read));
    QCOMPARE(s.result, CommandResult::not_ready);
    qInfo("first answer %ld ms after connecting, %ld ms after starting the script", ms_since(t0),
          ms_since(target_.started));
  }

  void handshakeLikeSmcTarget() {
    Client& c = *client_;
    Hello h;
    TelemetryHeader th;
    const auto t0 = Clock::now();
    QVERIFY(c.handshake(h, th));
    qInfo("HELLO answered in %ld ms (booted already)", ms_since(t0));
    QCOMPARE(h.role, Role::target);
    QCOMPARE(h.protocol_version, kProtocolVersion);
    QCOMPARE(h.schema_hash, schema_hash());  // the float build hashes the same tables as this one
    QCOMPARE(h.tick_Hz, 5000u);
    QCOMPARE(h.max_payload, static_cast<std::uint16_t>(kMaxPayload));
    QVERIFY2(h.firmware_id.view().starts_with("smc-firmware mps2-an386 "), h.firmware_id.c_str());
    QCOMPARE(th.channel_count, static_cast<std::uint8_t>(kChannelCount));
    for (std::size_t ch = 0; ch < kChannelCount; ++ch) {
      QCOMPARE(QByteArray(th.channels[ch].name.c_str()), QByteArray(kChannels[ch]));
      QCOMPARE(QByteArray(th.channels[ch].unit.c_str()), QByteArray(kUnits[ch]));
      QCOMPARE(th.channels[ch].scale, 1.0f);
    }
  }

  void parametersHoldFloatDefaults() {
    // Every row of the three tables reads back as its default rounded to the firmware's float.
    Client& c = *client_;
    std::size_t rows = 0;
    for (std::uint8_t table = 0; table < kParamTableCount; ++table) {
      const auto t = static_cast<ParamTable>(table);
      for (std::uint16_t row = 0; row < param_table_size(t); ++row, ++rows) {
        const ParamId id{t, row};
        ParamValue v;
        QVERIFY(read_param_value(c, id, v));
        QCOMPARE(v.status, ParamStatus::ok);
        const double expected = static_cast<float>(param_spec(id)->default_value);
        QVERIFY2(v.value == expected, qPrintable(QStringLiteral("%1 = %2, expected %3")
                                                     .arg(param_spec(id)->key)
                                                     .arg(v.value, 0, 'g', 17)
                                                     .arg(expected, 0, 'g', 17)));
      }
    }
    ParamId s0{};
    QVERIFY(find_param("hosm_s0_rad_per_s", s0));
    ParamValue v;
    QVERIFY(read_param_value(c, s0, v));
    QVERIFY(std::isinf(v.value) && v.value > 0);
    QVERIFY(rows > 40);
  }

  void parameterWritesReadBack() {
    Client& c = *client_;
    ParamId w{}, f{}, div{};
    QVERIFY(find_param("hosm_W", w));
    QVERIFY(find_param("f_current_Hz", f));
    QVERIFY(find_param("position_divider", div));
    ParamValue v;
    QVERIFY(write_param_value(c, w, 7.5, v));  // in range: accepted, answered with the value held
    QCOMPARE(v.status, ParamStatus::ok);
    QCOMPARE(v.value, 7.5);
    QVERIFY(read_param_value(c, w, v));
    QCOMPARE(v.value, 7.5);
    QVERIFY(write_param_value(c, w, 2e4, v));  // above 1e4: refused, the value unchanged
    QCOMPARE(v.status, ParamStatus::above_max);
    QCOMPARE(v.value, 7.5);
    QVERIFY(write_param_value(c, w, -1.0, v));
    QCOMPARE(v.status, ParamStatus::below_min);
    QVERIFY(write_param_value(c, w, std::numeric_limits<double>::quiet_NaN(), v));
    QCOMPARE(v.status, ParamStatus::not_a_number);
    QCOMPARE(v.value, 7.5);
    QVERIFY(write_param_value(c, w, 0.1, v));  // held as the float nearest 0.1
    QCOMPARE(v.status, ParamStatus::ok);
    QCOMPARE(v.value, static_cast<double>(0.1f));
    QVERIFY(write_param_value(c, div, 2.5, v));
    QCOMPARE(v.status, ParamStatus::not_integer);
    QVERIFY(write_param_value(c, f, 20000.0, v));  // the loop rates define the tick: read-only
    QCOMPARE(v.status, ParamStatus::read_only);
    QCOMPARE(v.value, 10000.0);
    QVERIFY(write_param_value(c, f, 10000.0, v));  // writing the value held is fine
    QCOMPARE(v.status, ParamStatus::ok);
    QVERIFY(write_param_value(c, w, 7.5, v));
    QCOMPARE(v.status, ParamStatus::ok);
  }

  void heartbeatEcho() {
    Client& c = *client_;
    std::vector<double> rtt_ms;
    for (std::uint32_t i = 1; i <= 50; ++i) {
      c.frames.clear();
      const auto t0 = Clock::now();
      QVERIFY(c.send(Heartbeat{i}));
      Heartbeat echo;
      QVERIFY(c.wait_for(echo, 2000));
      rtt_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      QCOMPARE(echo.counter, i);
    }
    qInfo("heartbeat round trip over QEMU TCP: median %.2f ms, min %.2f, max %.2f (50 echoes)",
          median(rtt_ms), *std::min_element(rtt_ms.begin(), rtt_ms.end()),
          *std::max_element(rtt_ms.begin(), rtt_ms.end()));
  }

  void tableReferenceRefused() {
    // A reference table lives on the host (it is not in the parameter set): the firmware refuses
    // to run one, and stays idle.
    Client& c = *client_;
    SetReference table;
    table.params.ref_kind = 5;
    c.frames.clear();
    QVERIFY(c.send(table));
    Status s;
    QVERIFY(c.wait_for(s, 2000));
    QCOMPARE(s.result, CommandResult::ok);
    QVERIFY(c.send(StartRun{1, 0, 0}));
    QVERIFY(c.wait_for(s, 2000));
    QCOMPARE(s.answers, static_cast<std::uint8_t>(MsgType::start_run));
    QCOMPARE(s.result, CommandResult::invalid_value);
    QCOMPARE(s.state, TargetState::idle);
    QVERIFY(c.send(SetReference{}));  // back to the paper's cos1
    QVERIFY(c.wait_for(s, 2000));
    QCOMPARE(s.result, CommandResult::ok);
  }

  void statsReportTheStack() {
    // --stats-ms 100: the firmware reports its counters on QEMU's stderr (semihosting).
    const auto t0 = Clock::now();
    static const QRegularExpression stats(R"(smc-firmware: t \d+ ms.*stack (\d+)/(\d+) B[^\n]*\n)");
    QRegularExpressionMatch m;
    while (ms_since(t0) < 2000) {
      target_.proc.waitForReadyRead(50);
      target_.drain();
      auto it = stats.globalMatch(target_.err);
      while (it.hasNext()) m = it.next();
      if (m.hasMatch() && m.capturedStart() > 0 && ms_since(t0) > 150) break;
    }
    QVERIFY2(m.hasMatch(), qPrintable(target_.err));
    const int used = m.captured(1).toInt(), size = m.captured(2).toInt();
    QVERIFY(used > 0 && used < size / 2);
    QVERIFY2(m.captured(0).contains(", mode pil, "), qPrintable(m.captured(0)));  // --mode reached it
    qInfo("%s", qPrintable(m.captured(0).trimmed()));
  }

  void faultIsReportedAndExits4() {
    QemuTarget t;
    const QString where = t.start({"--fault-test"});
    QVERIFY2(!where.isEmpty(), qPrintable(t.err));
    Client c(Client::connect_tcp(where.section(':', -1).toInt()));  // the firmware starts now
    QVERIFY(c.fd_ >= 0);
    QVERIFY(t.proc.waitForFinished(10000));
    t.drain();
    QCOMPARE(t.proc.exitStatus(), QProcess::NormalExit);
    QCOMPARE(t.proc.exitCode(), 4);
    QVERIFY2(t.err.contains("smc-firmware: HardFault: pc 0x"), qPrintable(t.err));
    QVERIFY2(t.err.contains("cfsr 0x00010000"), qPrintable(t.err));  // UNDEFINSTR: the udf
  }

  void bootToHello() {
    // The firmware boots when the client connects (wait=on); a HELLO sent at once waits in the socket
    // until the UART takes bytes, and is answered after the boot.
    QemuTarget t;
    const QString where = t.start();
    QVERIFY2(!where.isEmpty(), qPrintable(t.err));
    const long ready_ms = ms_since(t.started);
    const int port = where.section(':', -1).toInt();
    const auto t0 = Clock::now();
    auto c = std::make_unique<Client>(Client::connect_tcp(port));
    QVERIFY(c->fd_ >= 0);
    Hello mine;
    mine.schema_hash = schema_hash();
    QVERIFY(c->send(mine));
    Hello h;
    QVERIFY(c->wait_for(h, 5000));
    const long hello_ms = ms_since(t0);
    TelemetryHeader th;
    QVERIFY(c->wait_for(th, 2000));
    qInfo(
        "boot to HELLO: ready line %ld ms after starting the script, HELLO answered %ld ms after connecting",
        ready_ms, hello_ms);
    // A second client once the first has left (as smc-link does: one command per connection).
    c = std::make_unique<Client>(Client::connect_tcp(port));
    QVERIFY(c->fd_ >= 0);
    QVERIFY(c->handshake(h, th));
    QCOMPARE(h.schema_hash, schema_hash());
    QCOMPARE(th.channel_count, static_cast<std::uint8_t>(kChannelCount));
  }

  void icountBootsAndAnswers() {
    // --icount 3: deterministic virtual time (8 ns per instruction); the link works the same.
    QemuTarget t;
    const QString where = t.start({}, {"--icount", "3"});
    QVERIFY2(!where.isEmpty(), qPrintable(t.err));
    Client c(Client::connect_tcp(where.section(':', -1).toInt()));
    Hello h;
    TelemetryHeader th;
    QVERIFY(c.handshake(h, th));
    QCOMPARE(h.schema_hash, schema_hash());
    QVERIFY(t.proc.state() == QProcess::Running);
    QStringList qemu_args;
    for (const qint64 pid : children_named(t.proc.processId(), QStringLiteral("qemu-system-arm"))) {
      QFile cmd(QStringLiteral("/proc/%1/cmdline").arg(pid));
      QVERIFY(cmd.open(QIODevice::ReadOnly));
      qemu_args = QString::fromUtf8(cmd.readAll()).split(QChar(0));
    }
    QVERIFY2(qemu_args.contains("shift=3,align=off"), qPrintable(qemu_args.join(' ')));
  }

  void badOptionExits2() {
    QemuTarget t;
    const QString where = t.start({"--bogus"});
    QVERIFY2(!where.isEmpty(), qPrintable(t.err));
    Client c(Client::connect_tcp(where.section(':', -1).toInt()));
    QVERIFY(t.proc.waitForFinished(10000));
    t.drain();
    QCOMPARE(t.proc.exitCode(), 2);
    QVERIFY2(t.err.contains("smc-firmware: bad option: --bogus"), qPrintable(t.err));
  }

  void killedScriptTakesQemu() {
    QemuTarget t;
    QVERIFY(!t.start().isEmpty());
    const qint64 script = t.proc.processId();
    const QList<qint64> qemu = children_named(script, QStringLiteral("qemu-system-arm"));
    QCOMPARE(qemu.size(), 1);
    t.proc.kill();  // SIGKILL: no trap runs; QEMU's parent-death signal must end it
    QVERIFY(t.proc.waitForFinished(5000));
    QVERIFY2(gone_within(qemu.front(), 2000), "QEMU outlived a killed qemu-target");
  }

  void exitsWithItsParent() {
    // A shell starts the script in the background, prints its pid and exits: script and QEMU must go.
    QProcess sh;
    sh.start(
        QStringLiteral("/bin/sh"),
        {QStringLiteral("-c"),
         QStringLiteral("\"$0\" --elf \"$1\" --port 0 --exit-with-parent 2>/dev/null & echo $!; sleep 1"),
         QStringLiteral(SMC_QEMU_TARGET_SCRIPT), QStringLiteral(SMC_FIRMWARE_ELF)});
    QVERIFY(sh.waitForReadyRead(5000));
    const qint64 script = QString::fromUtf8(sh.readAllStandardOutput()).trimmed().toLongLong();
    QVERIFY(script > 0);
    QList<qint64> qemu;
    const auto t0 = Clock::now();
    while (qemu.isEmpty() && ms_since(t0) < 3000) {
      QThread::msleep(20);
      qemu = children_named(script, QStringLiteral("qemu-system-arm"));
    }
    QCOMPARE(qemu.size(), 1);
    QVERIFY(sh.waitForFinished(5000));
    QVERIFY2(gone_within(script, 3000), "qemu-target outlived its parent");
    QVERIFY2(gone_within(qemu.front(), 2000), "QEMU outlived the parent of qemu-target");
  }

  void cleanupTestCase() {
    client_.reset();
    const qint64 script = target_.proc.processId();
    const QList<qint64> qemu = children_named(script, QStringLiteral("qemu-system-arm"));
    QCOMPARE(qemu.size(), 1);
    target_.proc.terminate();  // SIGTERM to the script: QEMU goes with it
    QVERIFY(target_.proc.waitForFinished(5000));
    QVERIFY(gone_within(qemu.front(), 2000));
  }
};

QTEST_GUILESS_MAIN(TestFirmwareQemu)
#include "test_firmware_qemu.moc"
