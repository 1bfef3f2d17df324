// The virtual target smc-target as a process, driven by a plain POSIX client speaking smc_protocol:
// over TCP (--tcp 0 --speed 4) the paper run arrives complete (no sequence gap, 10 000 samples) and
// equal to the same scenario simulated in-process; with --corrupt-bytes 1 the decoder counts the
// damage and every frame it delivers decodes and is right; a run without heartbeats faults; a stall
// freezes the target without losing frames; --close-after-ms exits with code 3; and a run over a
// socat pty pair (skipped when socat is not installed).
#include <signal.h>
#include <QFile>
#include <QProcess>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QTest>
#include <QThread>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <map>
#include <vector>

#include "hardware/protocol/frame.h"
#include "hardware/protocol/messages.h"
#include "hardware/protocol/schema.h"
#include "hardware/protocol/sequence.h"
#include "model/closed_loop.h"
#include "model/scenario.h"
#include "model/sinks.h"

using namespace smc::protocol;
using Clock = std::chrono::steady_clock;

namespace {

const char* const kChannels[] = {"theta_ref", "theta", "omega_ref", "omega", "theta_err", "omega_err",
                                 "i_qse_ref", "i_qse", "i_dse",     "s",     "v_dse",     "v_qse"};
constexpr std::size_t kChannelCount = 12;
constexpr double kGainW = 9.0;  // written over the link before the run (paper default 8)

long ms_since(Clock::time_point t0) {
  return static_cast<long>(std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0).count());
}

// The paper run simulated here, as float channel values per tick, with the gain the link writes.
const std::vector<std::array<float, kChannelCount>>& reference_run() {
  static const auto samples = [] {
    smc::model::Scenario s = smc::model::paper_scenario();
    s.gains.hosm_W = kGainW;
    smc::model::ClosedLoop loop(s);
    smc::model::RecorderSink rec;
    loop.run(rec);
    std::vector<std::array<float, kChannelCount>> out;
    for (const auto& sample : rec.samples) {
      std::array<float, kChannelCount> v{};
      for (std::size_t c = 0; c < kChannelCount; ++c)
        for (const auto& col : smc::model::kSampleColumns)
          if (std::strcmp(col.name, kChannels[c]) == 0) v[c] = static_cast<float>(sample.*col.field);
      out.push_back(v);
    }
    return out;
  }();
  return samples;
}

struct Captured {
  std::uint8_t type;
  std::vector<std::uint8_t> payload;
};

// A host over a file descriptor (TCP socket or pty): frames out, decoded frames in.
class Client {
 public:
  explicit Client(int fd) : fd_(fd) { fcntl(fd_, F_SETFL, fcntl(fd_, F_GETFL, 0) | O_NONBLOCK); }
  ~Client() {
    if (fd_ >= 0) ::close(fd_);
  }
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  static int connect_tcp(int port) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      ::close(fd);
      return -1;
    }
    return fd;
  }

  template <typename M>
  bool send(const M& m) {
    std::array<std::uint8_t, kMaxFrameSize> f{};
    const std::size_t n = encode_message(m, f);
    std::size_t done = 0;
    const auto t0 = Clock::now();
    while (done < n && ms_since(t0) < 2000) {
      const ssize_t put = ::write(fd_, f.data() + done, n - done);
      if (put > 0)
        done += static_cast<std::size_t>(put);
      else if (put < 0 && errno != EAGAIN && errno != EINTR)
        return false;
      else
        pump(1);
    }
    return done == n;
  }

  // Reads what arrives within timeout_ms (returns at the first data); false on end of stream.
  bool pump(int timeout_ms) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return true;
    std::array<std::uint8_t, 65536> buf{};
    for (;;) {
      const ssize_t got = ::read(fd_, buf.data(), buf.size());
      if (got > 0) {
        decoder.feed(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(got)),
                     [&](const Frame& f) {
                       frames.push_back({f.type, {f.payload.begin(), f.payload.end()}});
                     });
        continue;
      }
      if (got == 0) {
        eof = true;
        return false;
      }
      return errno == EAGAIN || errno == EINTR;
    }
  }

  // Pumps until a frame of M's type arrives; the frames before it are moved to `skipped`.
  template <typename M>
  bool wait_for(M& m, int timeout_ms) {
    const auto t0 = Clock::now();
    for (;;) {
      while (!frames.empty()) {
        Captured c = std::move(frames.front());
        frames.pop_front();
        if (c.type == static_cast<std::uint8_t>(M::kType) &&
            decode_message(Frame{c.type, c.payload}, m) == DecodeStatus::ok)
          return true;
        skipped.push_back(std::move(c));
      }
      if (ms_since(t0) > timeout_ms || !pump(10)) return false;
    }
  }

  // HELLO until both the HELLO and the TELEMETRY_HEADER are back intact (a noisy link may eat one).
  bool handshake(Hello& theirs, TelemetryHeader& header, int attempts = 20) {
    Hello mine;
    mine.role = Role::host;
    mine.schema_hash = schema_hash();
    mine.firmware_id.assign("test_smc_target");
    for (int a = 0; a < attempts; ++a) {
      frames.clear();
      if (!send(mine)) return false;
      bool got_hello = false, got_header = false;
      const auto t0 = Clock::now();
      while (ms_since(t0) < 300 && !(got_hello && got_header)) {
        pump(10);
        while (!frames.empty()) {
          const Captured c = std::move(frames.front());
          frames.pop_front();
          got_hello = got_hello || decode_message(Frame{c.type, c.payload}, theirs) == DecodeStatus::ok;
          got_header = got_header || decode_message(Frame{c.type, c.payload}, header) == DecodeStatus::ok;
        }
      }
      if (got_hello && got_header) return true;
    }
    return false;
  }

  int fd_;
  FrameDecoder decoder;
  std::deque<Captured> frames;
  std::vector<Captured> skipped;
  bool eof = false;
};

// Starts smc-target with `args` and waits for its ready line; returns the text after "on ".
struct TargetProcess {
  QProcess proc;
  QString err;
  QString start(const QStringList& args) {
    // A crashed test must not leave a target ticking behind it.
    proc.start(QStringLiteral(SMC_TARGET_PATH), QStringList(args) << QStringLiteral("--exit-with-parent"));
    if (!proc.waitForStarted(5000)) return {};
    static const QRegularExpression ready(R"(smc-target: (?:listening|ready) on (\S+))");
    const auto t0 = Clock::now();
    while (ms_since(t0) < 10000) {
      proc.waitForReadyRead(100);
      err += QString::fromUtf8(proc.readAllStandardError());
      if (const auto m = ready.match(err); m.hasMatch()) return m.captured(1);
      if (proc.state() == QProcess::NotRunning) return {};
    }
    return {};
  }
  int port(const QString& where) const { return where.section(':', -1).toInt(); }
  // SIGTERM, then the exit code (-1 if it did not exit cleanly).
  int stop() {
    if (proc.state() != QProcess::NotRunning) {
      proc.terminate();
      if (!proc.waitForFinished(5000)) {
        proc.kill();
        proc.waitForFinished(2000);
        return -1;
      }
    }
    err += QString::fromUtf8(proc.readAllStandardError());
    return proc.exitStatus() == QProcess::NormalExit ? proc.exitCode() : -1;
  }
  ~TargetProcess() {
    if (proc.state() != QProcess::NotRunning) {
      proc.kill();
      proc.waitForFinished(2000);
    }
  }
};

struct RunResult {
  Status start{};
  Status end{};
  bool ended = false;
  std::vector<Telemetry> frames;  // as delivered, in order
  SequenceTracker seq;
  long longest_silence_ms = 0;    // the longest wall-time gap between two received frames during the run
  std::uint64_t undecodable = 0;  // delivered frames whose payload did not decode
  std::uint64_t unexpected = 0;   // delivered frames of a type a run does not send
};

// START_RUN, heartbeats every 50 ms (unless `heartbeats` is false), TELEMETRY until the unsolicited
// STATUS that ends the run (or, on a lossy link, `quiet_ms` without any frame once data came).
RunResult run(Client& c, StartRun start, bool heartbeats = true, int timeout_ms = 30000,
              int quiet_ms = 1500) {
  RunResult r;
  c.frames.clear();
  c.send(start);
  std::uint32_t hb = 0;
  auto last_hb = Clock::now() - std::chrono::seconds(1);
  auto last_frame = Clock::now();
  const auto t0 = Clock::now();
  bool started = false;
  while (ms_since(t0) < timeout_ms && !r.ended) {
    if (heartbeats && ms_since(last_hb) >= 50) {
      c.send(Heartbeat{hb++});
      last_hb = Clock::now();
    }
    if (!c.pump(5)) break;
    if (!c.frames.empty()) {
      r.longest_silence_ms = started ? std::max(r.longest_silence_ms, ms_since(last_frame)) : 0;
      last_frame = Clock::now();
    } else if (started && ms_since(last_frame) > quiet_ms) {
      break;
    }
    while (!c.frames.empty()) {
      const Captured f = std::move(c.frames.front());
      c.frames.pop_front();
      const Frame fr{f.type, f.payload};
      switch (static_cast<MsgType>(f.type)) {
        case MsgType::telemetry: {
          Telemetry t;
          if (decode_message(fr, t) != DecodeStatus::ok) {
            ++r.undecodable;
            break;
          }
          if (r.frames.empty()) r.seq.restart();
          r.seq.on_sequence(t.sequence);
          r.frames.push_back(t);
          started = true;
          break;
        }
        case MsgType::status: {
          Status s;
          if (decode_message(fr, s) != DecodeStatus::ok) {
            ++r.undecodable;
            break;
          }
          if (s.answers == static_cast<std::uint8_t>(MsgType::start_run)) {
            r.start = s;
            started = true;
          } else if (s.answers == 0) {
            r.end = s;
            r.ended = true;
          }
          break;
        }
        case MsgType::heartbeat: {
          Heartbeat h;
          if (decode_message(fr, h) != DecodeStatus::ok) ++r.undecodable;
          break;
        }
        default:
          ++r.unexpected;  // nothing else is sent during a run
          break;
      }
    }
  }
  return r;
}

// Every sample of every frame equals the in-process simulation at its tick; returns the samples seen.
std::size_t compare_with_reference(const RunResult& r, std::uint64_t run_start_tick, QString& why) {
  const auto& ref = reference_run();
  std::size_t n = 0;
  for (const auto& t : r.frames) {
    for (std::size_t i = 0; i < t.sample_count; ++i) {
      const std::uint64_t k = t.tick + i * t.decimation - run_start_tick;
      if (k >= ref.size()) {
        why = QStringLiteral("sample at run tick %1 beyond the reference's %2").arg(k).arg(ref.size());
        return n;
      }
      for (std::size_t c = 0; c < kChannelCount; ++c) {
        const double a = t.value(i, c), b = ref[k][c];
        if (!(std::abs(a - b) <= 1e-5 * std::abs(b) + 1e-6)) {
          why = QStringLiteral("run tick %1 channel %2: target %3, simulation %4")
                    .arg(k)
                    .arg(kChannels[c])
                    .arg(a, 0, 'g', 9)
                    .arg(b, 0, 'g', 9);
          return n;
        }
      }
      ++n;
    }
  }
  return n;
}

// CPU seconds (user + system) the process has used so far, from /proc (-1 if unreadable).
double cpu_seconds(qint64 pid) {
  QFile f(QStringLiteral("/proc/%1/stat").arg(pid));
  if (!f.open(QIODevice::ReadOnly)) return -1.0;
  const QString text = QString::fromLatin1(f.readAll());
  const QStringList fields = text.mid(text.lastIndexOf(')') + 2).split(' ');  // from field 3, "state"
  if (fields.size() < 13) return -1.0;
  return (fields[11].toDouble() + fields[12].toDouble()) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// PARAM_WRITE hosm_W until its PARAM_VALUE comes back (a noisy link may eat the answer; the write is
// idempotent). Returns the answer's status.
ParamStatus write_gain(Client& c, double value) {
  ParamId w{};
  find_param("hosm_W", w);
  for (int attempt = 0; attempt < 20; ++attempt) {
    c.frames.clear();
    c.send(ParamWrite{w, value});
    ParamValue v;
    if (c.wait_for(v, 300) && v.id == w) return v.value == value ? v.status : ParamStatus::busy;
  }
  return ParamStatus::unknown_table;
}

}  // namespace

class TestSmcTarget : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QVERIFY(reference_run().size() == 10000); }

  void paperRunOverTcpMatchesSimulation() {
    TargetProcess p;
    const QString where = p.start({"--tcp", "0", "--speed", "4"});
    QVERIFY2(!where.isEmpty(), qPrintable(p.err));
    Client c(Client::connect_tcp(p.port(where)));
    QVERIFY(c.fd_ >= 0);
    Hello h;
    TelemetryHeader th;
    QVERIFY(c.handshake(h, th));
    QCOMPARE(h.role, Role::target);
    QCOMPARE(h.tick_Hz, 5000u);
    QCOMPARE(h.schema_hash, schema_hash());
    QVERIFY(h.firmware_id.view().starts_with("smc-target "));
    QCOMPARE(th.channel_count, std::uint8_t{12});
    for (std::size_t ch = 0; ch < kChannelCount; ++ch) {
      QCOMPARE(QByteArray(th.channels[ch].name.c_str()), QByteArray(kChannels[ch]));
      QCOMPARE(th.channels[ch].scale, 1.0f);
    }
    QCOMPARE(QByteArray(th.channels[9].unit.c_str()), QByteArray("rad/s"));  // s

    QCOMPARE(write_gain(c, kGainW), ParamStatus::ok);
    ParamValue v;
    ParamId fi{};
    QVERIFY(find_param("f_current_Hz", fi));
    QVERIFY(c.send(ParamWrite{fi, 20000.0}));
    QVERIFY(c.wait_for(v, 2000));
    QCOMPARE(v.status, ParamStatus::read_only);
    QCOMPARE(v.value, 10000.0);

    const double cpu0 = cpu_seconds(p.proc.processId());
    const auto t0 = Clock::now();
    const RunResult r = run(c, StartRun{1, 0, 0});
    const long wall_ms = ms_since(t0);
    const double cpu_s = cpu_seconds(p.proc.processId()) - cpu0;
    QCOMPARE(r.start.result, CommandResult::ok);
    QCOMPARE(r.start.state, TargetState::running);
    QVERIFY(r.ended);
    QCOMPARE(r.end.state, TargetState::idle);
    QCOMPARE(r.end.fault, FaultCode::none);
    QCOMPARE(r.seq.lost(), std::uint64_t{0});
    QCOMPARE(r.seq.out_of_order(), std::uint64_t{0});
    QCOMPARE(r.undecodable, std::uint64_t{0});
    QCOMPARE(r.unexpected, std::uint64_t{0});
    QVERIFY(!r.frames.empty());
    QCOMPARE(r.frames.front().sequence, 0u);
    QCOMPARE(r.frames.front().tick, r.start.tick);  // the run's first tick is its first sample
    std::uint64_t next_tick = r.start.tick;
    for (const auto& t : r.frames) {
      QCOMPARE(t.tick, next_tick);
      QCOMPARE(t.decimation, std::uint16_t{1});
      next_tick += t.sample_count;
    }
    QString why;
    QCOMPARE(compare_with_reference(r, r.start.tick, why), std::size_t{10000});
    QVERIFY2(why.isEmpty(), qPrintable(why));
    // 2 s simulated at speed 4: about 0.5 s of wall time (generous bounds for a loaded machine).
    QVERIFY2(wall_ms >= 450 && wall_ms < 5000, qPrintable(QString::number(wall_ms)));
    qInfo("paper run at speed 4: %zu frames, 10000 samples in %ld ms wall, smc-target CPU %.0f %% of a core",
          r.frames.size(), wall_ms, 100.0 * cpu_s * 1000.0 / static_cast<double>(wall_ms));
    QCOMPARE(p.stop(), 0);
  }

  void realTimeAtSpeed1() {
    TargetProcess p;
    const QString where = p.start({"--tcp", "0"});
    QVERIFY2(!where.isEmpty(), qPrintable(p.err));
    Client c(Client::connect_tcp(p.port(where)));
    Hello h;
    TelemetryHeader th;
    QVERIFY(c.handshake(h, th));
    QCOMPARE(write_gain(c, kGainW), ParamStatus::ok);
    const qint64 pid = p.proc.processId();
    double cpu0 = cpu_seconds(pid);
    QTest::qWait(500);
    const double idle_pct = 100.0 * (cpu_seconds(pid) - cpu0) / 0.5;
    cpu0 = cpu_seconds(pid);
    const auto t0 = Clock::now();
    const RunResult r = run(c, StartRun{1, 0, 5000});  // 1 s simulated
    const long wall_ms = ms_since(t0);
    const double run_pct = 100.0 * (cpu_seconds(pid) - cpu0) * 1000.0 / static_cast<double>(wall_ms);
    QVERIFY(r.ended);
    QCOMPARE(r.end.state, TargetState::idle);
    QCOMPARE(r.seq.lost(), std::uint64_t{0});
    QString why;
    QCOMPARE(compare_with_reference(r, r.start.tick, why), std::size_t{5000});
    QVERIFY2(why.isEmpty(), qPrintable(why));
    // Real time: 1 s of simulated time takes about 1 s of wall time (less at most the 50 ms catch-up).
    QVERIFY2(wall_ms >= 900 && wall_ms < 3000, qPrintable(QString::number(wall_ms)));
    qInfo("speed 1: 5000 samples in %ld ms wall; smc-target CPU %.1f %% of a core running, %.1f %% idle",
          wall_ms, run_pct, idle_pct);
    QCOMPARE(p.stop(), 0);
  }

  void corruptedBytesAreCaught() {
    TargetProcess p;
    const QString where = p.start({"--tcp", "0", "--speed", "4", "--corrupt-bytes", "1", "--seed", "7"});
    QVERIFY2(!where.isEmpty(), qPrintable(p.err));
    Client c(Client::connect_tcp(p.port(where)));
    QVERIFY(c.fd_ >= 0);
    Hello h;
    TelemetryHeader th;
    QVERIFY(c.handshake(h, th));
    QCOMPARE(th.channel_count, std::uint8_t{12});
    QCOMPARE(write_gain(c, kGainW), ParamStatus::ok);
    // One sample per frame (74 bytes): about half survive 1 % byte corruption; 1034-byte frames would not.
    const RunResult r = run(c, StartRun{1, 1, 0});
    const auto& d = c.decoder.counters();
    QVERIFY(d.crc_errors + d.length_errors > 100);
    QCOMPARE(r.undecodable, std::uint64_t{0});
    QCOMPARE(r.unexpected, std::uint64_t{0});
    QVERIFY2(r.frames.size() > 3000 && r.frames.size() < 7000, qPrintable(QString::number(r.frames.size())));
    QVERIFY(r.seq.lost() > 3000);
    QVERIFY(r.seq.received() + r.seq.lost() <= 10000);
    QCOMPARE(r.seq.out_of_order(), std::uint64_t{0});
    for (const auto& t : r.frames)
      QCOMPARE(t.tick - t.sequence, r.frames.front().tick - r.frames.front().sequence);
    // The run start's STATUS may have been lost: the first frame's sequence and tick give the start.
    const std::uint64_t start_tick = r.frames.front().tick - r.frames.front().sequence;
    QString why;
    QCOMPARE(compare_with_reference(r, start_tick, why), r.frames.size());
    QVERIFY2(why.isEmpty(), qPrintable(why));
    qInfo("1 %% corruption: %zu of 10000 frames delivered, %llu lost, %llu CRC and %llu length errors",
          r.frames.size(), static_cast<unsigned long long>(r.seq.lost()),
          static_cast<unsigned long long>(d.crc_errors), static_cast<unsigned long long>(d.length_errors));
    QCOMPARE(p.stop(), 0);
  }

  void missingHeartbeatsFaultTheRun() {
    TargetProcess p;
    const QString where = p.start({"--tcp", "0", "--speed", "1"});
    QVERIFY2(!where.isEmpty(), qPrintable(p.err));
    Client c(Client::connect_tcp(p.port(where)));
    Hello h;
    TelemetryHeader th;
    QVERIFY(c.handshake(h, th));
    const auto t0 = Clock::now();
    const RunResult r = run(c, StartRun{1, 0, 0}, false, 5000);
    const long wall_ms = ms_since(t0);
    QVERIFY(r.ended);
    QCOMPARE(r.end.state, TargetState::faulted);
    QCOMPARE(r.end.fault, FaultCode::heartbeat_timeout);
    QVERIFY2(wall_ms >= 200 && wall_ms < 2000, qPrintable(QString::number(wall_ms)));
    QCOMPARE(r.seq.lost(), std::uint64_t{0});
    // The last 50 ticks ramp i*_qse to zero: the final sample commands no torque.
    const Telemetry& last = r.frames.back();
    QCOMPARE(last.value(last.sample_count - 1, 6), 0.0f);
    // Faulted: START_RUN refused until STOP acknowledges.
    c.frames.clear();
    QVERIFY(c.send(StartRun{}));
    Status s;
    QVERIFY(c.wait_for(s, 2000));
    QCOMPARE(s.result, CommandResult::faulted);
    QVERIFY(c.send(Stop{}));
    QVERIFY(c.wait_for(s, 2000));
    QCOMPARE(s.result, CommandResult::ok);
    QCOMPARE(s.state, TargetState::idle);
    QCOMPARE(p.stop(), 0);
  }

  void stallFreezesWithoutLoss() {
    TargetProcess p;
    const QString where = p.start({"--tcp", "0", "--speed", "4", "--stall-ms-at", "100:400"});
    QVERIFY2(!where.isEmpty(), qPrintable(p.err));
    Client c(Client::connect_tcp(p.port(where)));
    Hello h;
    TelemetryHeader th;
    QVERIFY(c.handshake(h, th));
    QCOMPARE(write_gain(c, kGainW), ParamStatus::ok);
    const RunResult r = run(c, StartRun{1, 0, 0});
    QVERIFY(r.ended);
    // Heartbeats sent during the stall are read first when it ends: the run goes on to completion.
    QCOMPARE(r.end.state, TargetState::idle);
    QCOMPARE(r.seq.lost(), std::uint64_t{0});
    QVERIFY2(r.longest_silence_ms >= 350, qPrintable(QString::number(r.longest_silence_ms)));
    QString why;
    QCOMPARE(compare_with_reference(r, r.start.tick, why), std::size_t{10000});
    QVERIFY2(why.isEmpty(), qPrintable(why));
    QCOMPARE(p.stop(), 0);
  }

  void closeAfterExitsWithCode3() {
    TargetProcess p;
    const QString where = p.start({"--tcp", "0", "--speed", "1", "--close-after-ms", "150"});
    QVERIFY2(!where.isEmpty(), qPrintable(p.err));
    Client c(Client::connect_tcp(p.port(where)));
    Hello h;
    TelemetryHeader th;
    QVERIFY(c.handshake(h, th));
    const auto t0 = Clock::now();
    const RunResult r = run(c, StartRun{1, 0, 0}, true, 5000);
    const long wall_ms = ms_since(t0);
    QVERIFY(!r.ended);  // no STATUS: the link was cut mid-run
    QVERIFY(c.eof);
    QVERIFY(!r.frames.empty());
    QVERIFY2(wall_ms >= 150 && wall_ms < 3000, qPrintable(QString::number(wall_ms)));
    QVERIFY(p.proc.waitForFinished(5000));
    QCOMPARE(p.proc.exitStatus(), QProcess::NormalExit);
    QCOMPARE(p.proc.exitCode(), 3);
  }

  // Running (a zombie waiting for its new parent to reap it counts as gone).
  static bool alive(qint64 pid) {
    QFile f(QStringLiteral("/proc/%1/stat").arg(pid));
    if (!f.open(QIODevice::ReadOnly)) return false;
    const QByteArray st = f.readAll();
    const qsizetype close = st.lastIndexOf(')');
    return close > 0 && close + 2 < st.size() && st[close + 2] != 'Z' && st[close + 2] != 'X';
  }

  void exitsWithItsParent() {
    // A shell starts the target in the background, prints its pid and exits: the target must go too.
    QProcess sh;
    sh.start(QStringLiteral("/bin/sh"),
             {QStringLiteral("-c"),
              QStringLiteral("\"$0\" --tcp 0 --exit-with-parent 2>/dev/null & echo $!; sleep 0.5"),
              QStringLiteral(SMC_TARGET_PATH)});
    QVERIFY(sh.waitForFinished(5000));
    const qint64 pid = QString::fromUtf8(sh.readAllStandardOutput()).trimmed().toLongLong();
    QVERIFY(pid > 0);
    const auto t0 = Clock::now();
    while (alive(pid) && ms_since(t0) < 3000) QThread::msleep(10);
    QVERIFY2(!alive(pid), "smc-target outlived its parent");

    // Without the flag it stays (so the test above can fail): started the same way, then stopped.
    QProcess sh2;
    sh2.start(QStringLiteral("/bin/sh"),
              {QStringLiteral("-c"), QStringLiteral("\"$0\" --tcp 0 2>/dev/null & echo $!; sleep 0.5"),
               QStringLiteral(SMC_TARGET_PATH)});
    QVERIFY(sh2.waitForFinished(5000));
    const qint64 pid2 = QString::fromUtf8(sh2.readAllStandardOutput()).trimmed().toLongLong();
    QVERIFY(pid2 > 0);
    QThread::msleep(300);
    QVERIFY(alive(pid2));
    ::kill(static_cast<pid_t>(pid2), SIGTERM);
  }

  void serialRunOverPty() {
    const QString socat = QStandardPaths::findExecutable("socat");
    if (socat.isEmpty())
      QSKIP("socat is not installed (scripts/deps.sh installs it): no pty pair for the serial test");
    QProcess pair;
    pair.start(socat, {"-d", "-d", "pty,raw,echo=0", "pty,raw,echo=0"});
    QVERIFY(pair.waitForStarted(5000));
    QString log;
    QStringList ptys;
    static const QRegularExpression pty(R"(PTY is (\S+))");
    const auto t0 = Clock::now();
    while (ptys.size() < 2 && ms_since(t0) < 5000) {
      pair.waitForReadyRead(100);
      log += QString::fromUtf8(pair.readAllStandardError());
      ptys.clear();
      for (auto it = pty.globalMatch(log); it.hasNext();) ptys << it.next().captured(1);
    }
    QVERIFY2(ptys.size() == 2, qPrintable(log));
    {
      TargetProcess p;
      const QString where = p.start({"--serial", ptys[0], "--speed", "4"});
      QVERIFY2(where == ptys[0], qPrintable(p.err));
      const int fd = ::open(ptys[1].toLocal8Bit().constData(), O_RDWR | O_NOCTTY | O_NONBLOCK);
      QVERIFY(fd >= 0);
      termios t{};
      QCOMPARE(tcgetattr(fd, &t), 0);
      cfmakeraw(&t);
      QCOMPARE(tcsetattr(fd, TCSANOW, &t), 0);
      Client c(fd);
      Hello h;
      TelemetryHeader th;
      QVERIFY(c.handshake(h, th));
      QCOMPARE(h.tick_Hz, 5000u);
      QCOMPARE(write_gain(c, kGainW), ParamStatus::ok);
      const RunResult r = run(c, StartRun{1, 0, 2500});  // half a simulated second
      QVERIFY(r.ended);
      QCOMPARE(r.end.state, TargetState::idle);
      QCOMPARE(r.seq.lost(), std::uint64_t{0});
      QString why;
      QCOMPARE(compare_with_reference(r, r.start.tick, why), std::size_t{2500});
      QVERIFY2(why.isEmpty(), qPrintable(why));
      QCOMPARE(p.stop(), 0);
    }
    pair.terminate();
    pair.waitForFinished(3000);
  }
};

QTEST_GUILESS_MAIN(TestSmcTarget)
#include "test_smc_target.moc"
