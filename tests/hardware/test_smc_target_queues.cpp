// smc-target's output queues against the real process (issue 10, defects 3 and 4): a TCP client that
// floods HELLO without reading keeps smc-target's memory bounded, is disconnected, and the next client
// is served; on a link that telemetry overloads (decimation 1 at --baud 1000000) heartbeat echoes
// come back within one maximum frame's time, the end-of-run STATUS and STOP's answer within two (the
// run's last telemetry still goes before them), and telemetry is what is dropped (sequence gaps).
#include <tuple>

#include "smc_target_client.h"

using namespace smc_target_test;

namespace {

// Resident memory of a process in KiB, from /proc/PID/status VmRSS (-1 if unreadable).
long vm_rss_kib(qint64 pid) {
  QFile f(QStringLiteral("/proc/%1/status").arg(pid));
  if (!f.open(QIODevice::ReadOnly)) return -1;
  for (const QByteArray& line : f.readAll().split('\n'))
    if (line.startsWith("VmRSS:")) return line.mid(6).trimmed().split(' ').front().toLong();
  return -1;
}

// Replies queued behind the telemetry would wait for the 64 KiB queue to drain at 100 000 bytes/s:
// about 650 ms. Ahead of it they wait one maximum frame (1034 bytes, ~10 ms) plus the target's 1 ms
// loop and the test's polling. The bound sits between the two, far from both, so a loaded 2-core
// machine (or a sanitizer build) does not fail it while a reply behind the telemetry still does.
constexpr long kReplyBoundMs = 150;
// The end-of-run STATUS (and STOP's answer after it) follows the run's last telemetry, of which a
// paced link keeps one maximum frame: two frames' time when ahead, the queue's drain time if not.
constexpr long kEndBoundMs = 150;

}  // namespace

class TestSmcTargetQueues : public QObject {
  Q_OBJECT
 private slots:
  void helloFloodWithoutReadingStaysBounded() {
    TargetProcess p;
    const QString where = p.start({"--tcp", "0"});
    QVERIFY2(!where.isEmpty(), qPrintable(p.err));
    const qint64 pid = p.proc.processId();
    const long rss0 = vm_rss_kib(pid);
    QVERIFY(rss0 > 0);

    // 64 HELLOs per write, as fast as the socket takes them; never a read.
    const int fd = Client::connect_tcp(p.port(where));
    QVERIFY(fd >= 0);
    fcntl(fd, F_SETFL, fcntl(fd, F_GETFL, 0) | O_NONBLOCK);
    Hello mine;
    mine.role = Role::host;
    mine.schema_hash = schema_hash();
    std::array<std::uint8_t, kMaxFrameSize> f{};
    const std::size_t n = encode_message(mine, f);
    std::vector<std::uint8_t> burst;
    for (int i = 0; i < 64; ++i) burst.insert(burst.end(), f.begin(), f.begin() + static_cast<long>(n));
    long peak = rss0;
    std::uint64_t sent = 0;
    bool disconnected = false;
    const auto t0 = Clock::now();
    auto last_sample = t0;
    while (!disconnected && ms_since(t0) < 4000) {
      const ssize_t put = ::send(fd, burst.data(), burst.size(), MSG_NOSIGNAL);
      if (put > 0) {
        sent += static_cast<std::uint64_t>(put);
      } else if (put < 0 && (errno == EAGAIN || errno == EINTR)) {
        pollfd pf{fd, POLLOUT, 0};
        ::poll(&pf, 1, 10);
      } else {
        disconnected = true;  // EPIPE / ECONNRESET: the target hung up
      }
      if (ms_since(last_sample) >= 20) {
        peak = std::max(peak, vm_rss_kib(pid));
        last_sample = Clock::now();
      }
    }
    const long flood_ms = ms_since(t0);
    peak = std::max(peak, vm_rss_kib(pid));
    ::close(fd);
    qInfo("HELLO flood: %.1f MB sent in %ld ms; VmRSS %ld KiB before, peak %ld KiB (+%ld)",
          static_cast<double>(sent) / 1e6, flood_ms, rss0, peak, peak - rss0);
    // The bound: the two rings (64 KiB + 1 MiB, the latter untouched without a run) and slack for
    // the allocator; the unbounded queue grew by about 20 MB/s.
    QVERIFY2(peak - rss0 < 4096, qPrintable(QString::number(peak - rss0)));
    // Policy: a client whose replies do not move for 1 s is disconnected.
    QVERIFY2(disconnected, "smc-target kept a client that does not read");
    QVERIFY(flood_ms < 3500);

    // Memory stays bounded afterwards and the next client is served.
    auto c = std::make_unique<Client>(Client::connect_tcp(p.port(where)));
    QVERIFY(c->fd_ >= 0);
    Hello h;
    TelemetryHeader th;
    QVERIFY(c->handshake(h, th));
    QCOMPARE(h.role, Role::target);
    QCOMPARE(write_gain(*c, kGainW), ParamStatus::ok);
    const long rss_after = vm_rss_kib(pid);
    qInfo("after the flood: VmRSS %ld KiB, a new client handshaken", rss_after);
    QVERIFY2(rss_after - rss0 < 4096, qPrintable(QString::number(rss_after - rss0)));
    c.reset();
    QCOMPARE(p.stop(), 0);
    QVERIFY2(p.err.contains("clients dropped for not reading"), qPrintable(p.err));
  }

  void repliesGoAheadOfTelemetry() {
    // Decimation 1 at speed 4: about 1 MB/s of telemetry for a 100 kB/s link; a 64 KiB telemetry queue
    // so that it fills (and drops) within the half-second run.
    TcpTarget target;
    QCOMPARE(target.open({"--speed", "4", "--baud", "1000000", "--queue-bytes", "65536"}), QString());
    auto [p, c, h, th] = std::tie(target.p, *target.c, target.h, target.th);
    QCOMPARE(write_gain(c, kGainW), ParamStatus::ok);

    long worst_echo_ms = 0, stop_ms = -1, end_ms = -1, end_after_stop_ms = -1;
    std::uint64_t echoes = 0, after_end = 0;
    SequenceTracker seq;
    std::map<std::uint32_t, Clock::time_point> sent;
    const auto run_once = [&](bool stop_after_200ms) {
      c.frames.clear();
      QVERIFY(c.send(StartRun{1, 0, 0}));
      const auto t0 = Clock::now();
      auto last_hb = t0 - std::chrono::seconds(1);
      Clock::time_point stop_sent{};
      bool stopped = false, ended = false, first = true;
      stop_ms = -1;
      std::uint32_t hb = 0;
      // A STOP ends the run (STATUS answers 0) and is answered (STATUS answers STOP): both awaited.
      while (!(ended && (!stop_after_200ms || stop_ms >= 0)) && ms_since(t0) < 5000) {
        if (ms_since(last_hb) >= 20) {
          sent[hb] = Clock::now();
          QVERIFY(c.send(Heartbeat{hb++}));
          last_hb = Clock::now();
        }
        if (stop_after_200ms && !stopped && ms_since(t0) >= 200) {
          QVERIFY(c.send(Stop{}));
          stop_sent = Clock::now();
          stopped = true;
        }
        QVERIFY(c.pump(1));
        while (!c.frames.empty()) {
          const Captured cap = std::move(c.frames.front());
          c.frames.pop_front();
          const Frame fr{cap.type, cap.payload};
          Heartbeat e;
          Status s;
          Telemetry t;
          if (decode_message(fr, e) == DecodeStatus::ok && sent.count(e.counter)) {
            worst_echo_ms = std::max(worst_echo_ms, ms_since(sent[e.counter]));
            ++echoes;
          } else if (decode_message(fr, t) == DecodeStatus::ok) {
            if (first) seq.restart();
            first = false;
            seq.on_sequence(t.sequence);
          } else if (decode_message(fr, s) == DecodeStatus::ok) {
            if (s.answers == static_cast<std::uint8_t>(MsgType::stop)) stop_ms = ms_since(stop_sent);
            if (s.answers == 0) {
              end_ms = ms_since(t0);
              if (stopped) end_after_stop_ms = ms_since(stop_sent);
              ended = true;
            }
          }
        }
      }
      QVERIFY(ended);
      // The telemetry still queued drains after the end: the frames after a gap show it.
      auto last_frame = Clock::now();
      while (ms_since(last_frame) < 150 && ms_since(t0) < 5000) {
        QVERIFY(c.pump(5));
        if (!c.frames.empty()) last_frame = Clock::now();
        for (; !c.frames.empty(); c.frames.pop_front()) {
          Telemetry t;
          if (decode_message(Frame{c.frames.front().type, c.frames.front().payload}, t) == DecodeStatus::ok) {
            seq.on_sequence(t.sequence);
            ++after_end;
          }
        }
      }
    };

    run_once(false);  // the paper run: 10 000 ticks, 500 ms of wall time at speed 4
    QVERIFY(!QTest::currentTestFailed());
    const long run_end_ms = end_ms;
    const std::uint64_t lost = seq.lost(), received = seq.received();
    qInfo(
        "overloaded link: end-of-run STATUS %ld ms after START_RUN; %llu telemetry frames received, "
        "%llu dropped (sequence gaps); worst heartbeat echo %ld ms over %llu",
        run_end_ms, static_cast<unsigned long long>(received), static_cast<unsigned long long>(lost),
        worst_echo_ms, static_cast<unsigned long long>(echoes));
    QVERIFY2(worst_echo_ms <= kReplyBoundMs, qPrintable(QString::number(worst_echo_ms)));
    QVERIFY2(run_end_ms < 500 + 250, qPrintable(QString::number(run_end_ms)));
    QVERIFY(lost > 100);                    // telemetry is what gives way
    QCOMPARE(after_end, std::uint64_t{0});  // the protocol's order: a run's telemetry, then its end
    QVERIFY(received > 20);

    worst_echo_ms = 0;
    run_once(true);
    QVERIFY(!QTest::currentTestFailed());
    qInfo(
        "STOP 200 ms into a run: the run's end STATUS after %ld ms, the STOP's after %ld ms; worst "
        "heartbeat echo %ld ms",
        end_after_stop_ms, stop_ms, worst_echo_ms);
    QVERIFY2(end_after_stop_ms >= 0 && end_after_stop_ms <= kEndBoundMs,
             qPrintable(QString::number(end_after_stop_ms)));
    QVERIFY2(stop_ms >= 0 && stop_ms <= kEndBoundMs, qPrintable(QString::number(stop_ms)));
    QVERIFY2(worst_echo_ms <= kReplyBoundMs, qPrintable(QString::number(worst_echo_ms)));
    // Replies cut in between frames and the rings' wrap (a 64 KiB ring of 1034-byte frames) never
    // tear or garble a frame: every byte the decoder saw was part of a valid one.
    QCOMPARE(c.decoder.counters().crc_errors, std::uint64_t{0});
    QCOMPARE(c.decoder.counters().length_errors, std::uint64_t{0});
    QCOMPARE(c.decoder.counters().bytes_skipped, std::uint64_t{0});
    QCOMPARE(p.stop(), 0);
  }
};

QTEST_GUILESS_MAIN(TestSmcTargetQueues)
#include "test_smc_target_queues.moc"
