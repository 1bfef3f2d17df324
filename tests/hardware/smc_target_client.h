#pragma once
// Test helpers for driving the real smc-target process: a plain POSIX client speaking smc_protocol,
// the target process itself, a run collector and the in-process reference run (test_smc_target).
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

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <map>
#include <memory>
#include <vector>

#include "hardware/protocol/frame.h"
#include "hardware/protocol/messages.h"
#include "hardware/protocol/schema.h"
#include "hardware/protocol/sequence.h"
#include "model/closed_loop.h"
#include "model/scenario.h"
#include "model/sinks.h"

namespace smc_target_test {

using namespace smc::protocol;
using Clock = std::chrono::steady_clock;

const char* const kChannels[] = {"theta_ref", "theta", "omega_ref", "omega", "theta_err", "omega_err",
                                 "i_qse_ref", "i_qse", "i_dse",     "s",     "v_dse",     "v_qse"};
constexpr std::size_t kChannelCount = 12;
constexpr double kGainW = 9.0;  // written over the link before the run (paper default 8)

long ms_since(Clock::time_point t0) {
  return static_cast<long>(std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - t0).count());
}

using ChannelRun = std::vector<std::array<float, kChannelCount>>;

// A scenario simulated here, as float channel values per tick (as smc-target sends them).
ChannelRun simulate_channels(const smc::model::Scenario& s) {
  smc::model::ClosedLoop loop(s);
  smc::model::RecorderSink rec;
  loop.run(rec);
  ChannelRun out;
  for (const auto& sample : rec.samples) {
    std::array<float, kChannelCount> v{};
    for (std::size_t c = 0; c < kChannelCount; ++c)
      for (const auto& col : smc::model::kSampleColumns)
        if (std::strcmp(col.name, kChannels[c]) == 0) v[c] = static_cast<float>(sample.*col.field);
    out.push_back(v);
  }
  return out;
}

// The paper run simulated here, with the gain the link writes.
const ChannelRun& reference_run() {
  static const auto samples = [] {
    smc::model::Scenario s = smc::model::paper_scenario();
    s.gains.hosm_W = kGainW;
    return simulate_channels(s);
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

#ifdef SMC_TARGET_PATH  // the smc-target process (a test of another target, e.g. the firmware, has none)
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
#endif  // SMC_TARGET_PATH

struct RunResult {
  Status start{};
  Status end{};
  bool ended = false;
  RunEnd run_end{};  // the run's accounting (protocol 3), if it came before the loop ended
  bool got_run_end = false;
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
        case MsgType::run_end: {
          if (decode_message(fr, r.run_end) != DecodeStatus::ok)
            ++r.undecodable;
          else
            r.got_run_end = true;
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

// Every sample of every frame equals the in-process simulation `ref` at its tick (by default the
// paper run, reference_run()); returns the samples seen.
std::size_t compare_with_reference(const RunResult& r, std::uint64_t run_start_tick, QString& why,
                                   const ChannelRun& ref = reference_run()) {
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

#ifdef SMC_TARGET_PATH
// A started smc-target (TCP, a free port) with a handshaken client: open() returns "" or what failed.
struct TcpTarget {
  TargetProcess p;
  std::unique_ptr<Client> c;
  Hello h;
  TelemetryHeader th;
  QString open(const QStringList& args) {
    const QString where = p.start(QStringList{"--tcp", "0"} << args);
    if (where.isEmpty()) return QStringLiteral("smc-target did not start: ") + p.err;
    c = std::make_unique<Client>(Client::connect_tcp(p.port(where)));
    if (c->fd_ < 0) return QStringLiteral("no TCP connection to ") + where;
    if (!c->handshake(h, th)) return QStringLiteral("no handshake with ") + where;
    return {};
  }
};
#endif  // SMC_TARGET_PATH

}  // namespace smc_target_test
