// TargetLink's run accounting against a scripted fake target on TCP (protocol 3): the run's first
// frame lost (t = 0 stays at the run's first tick, the loss is counted), its last frames lost
// (counted from RUN_END, though no sequence gap shows them), the end STATUS and RUN_END lost (the
// run still ends, on RUN_END's repeat after a heartbeat echo, well within 1 s), no RUN_END at all
// (ends unconfirmed after run_end_timeout_ms), and every START_RUN answer lost (t = 0 derived from a
// TELEMETRY's sequence number). A run with missing samples is never complete().
#include <QElapsedTimer>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <array>
#include <set>

#include "hardware/protocol/auth.h"
#include "hardware/protocol/schema.h"
#include "hardware/target_link.h"
#include "hardware/telemetry_recorder.h"
#include "tests/support/fake_target_server.h"

using namespace smc;
using namespace smc::hardware;
using namespace smc::protocol;

namespace {

constexpr std::uint64_t kFirstTick = 1000;
constexpr int kFrames = 5;
constexpr int kPerFrame = 4;  // samples per TELEMETRY (the run request asks for 4)

// A target in a few lines. A run: kFrames TELEMETRY frames of kPerFrame samples (one channel) from
// kFirstTick, sent at once except those in `lose`, then the end STATUS and RUN_END unless told to
// lose them. `run_end_on_heartbeat`: RUN_END (again) after the next heartbeat echo, like a target.
class ScriptedTarget : public test::FakeTargetServer {
 public:
  void answer(std::uint8_t type, CommandResult result, TargetState state, std::uint64_t tick) {
    Status st;
    st.state = state;
    st.answers = type;
    st.result = result;
    st.tick = tick;
    send(st);
  }
  RunEnd run_end() const {
    return RunEnd{7,
                  kFirstTick,
                  kFirstTick + kFrames * kPerFrame - 1,
                  1,
                  kFrames * kPerFrame,
                  kFrames,
                  TargetState::idle,
                  FaultCode::none};
  }
  void play_run() {
    for (int k = 0; k < kFrames; ++k) {
      if (lose.count(k)) continue;
      Telemetry t;
      t.sequence = static_cast<std::uint32_t>(k);
      t.tick = kFirstTick + static_cast<std::uint64_t>(k * kPerFrame);
      t.channel_count = 1;
      t.sample_count = kPerFrame;
      for (int i = 0; i < kPerFrame; ++i)
        t.values[static_cast<std::size_t>(i)] = static_cast<float>(k * kPerFrame + i);
      send(t);
    }
    last_frame_sent.start();
    if (!lose_end_status) answer(0, CommandResult::ok, TargetState::idle, kFirstTick + kFrames * kPerFrame);
    if (!lose_run_end) send(run_end());
    ended = true;
  }
  void on_frame(const Frame& f) override {
    switch (static_cast<MsgType>(f.type)) {
      case MsgType::hello: {
        Hello h;
        h.role = Role::target;
        h.schema_hash = schema_hash();
        h.tick_Hz = 5000;
        h.firmware_id.assign("scripted");
        send(h);
        TelemetryHeader th;
        th.channel_count = 1;
        th.channels[0].name.assign("n");
        th.channels[0].unit.assign("-");
        send(th);
        send(AuthChallenge{});  // no key, not required: a v3 target on a local link
        return;
      }
      case MsgType::heartbeat: {
        Heartbeat hb;
        if (decode_message(f, hb) != DecodeStatus::ok) return;
        send(hb);
        if (ended && run_end_on_heartbeat) send(run_end());
        return;
      }
      case MsgType::select_controller:
        return answer(f.type, CommandResult::ok, TargetState::idle, 900);
      case MsgType::set_reference:
        return answer(f.type, CommandResult::ok, TargetState::idle, 950);
      case MsgType::start_run:
        if (ended || started) {  // a retry: busy, with the running run's first tick
          return answer(f.type, CommandResult::busy, ended ? TargetState::idle : TargetState::running,
                        kFirstTick);
        }
        started = true;
        if (!lose_start_answer) answer(f.type, CommandResult::ok, TargetState::running, kFirstTick);
        QTimer::singleShot(30, this, [this] { play_run(); });
        return;
      default:
        return;
    }
  }

  std::set<int> lose;  ///< sequence numbers never sent
  bool lose_start_answer = false, lose_end_status = false, lose_run_end = false;
  bool run_end_on_heartbeat = false;
  bool started = false, ended = false;
  QElapsedTimer last_frame_sent;
};

}  // namespace

class TestLinkRuns : public QObject {
  Q_OBJECT

  QTemporaryDir dir;

  /// Connects, runs once against `fake`, and returns the summary (end "none" if the run never ended
  /// within `wait_ms`). `ended_ms`: from the target's last frame to run_finished.
  RunSummary run(ScriptedTarget& fake, LinkOptions o = {}, int wait_ms = 5000, qint64* ended_ms = nullptr) {
    TargetLink link;
    link.connect_to(LinkEndpoint::tcp(QStringLiteral("127.0.0.1"), fake.server.serverPort()), o);
    if (!QTest::qWaitFor([&] { return link.state() == LinkState::ready; }, 5000)) return {};
    QSignalSpy finished(&link, &TargetLink::run_finished);
    RunRequest req;
    req.samples_per_frame = kPerFrame;
    req.recording_path = dir.filePath(QStringLiteral("r.csv"));
    link.start_run(req);
    if (!finished.wait(wait_ms) && finished.isEmpty()) {
      RunSummary none;
      none.end = QStringLiteral("none");
      return none;
    }
    if (ended_ms) *ended_ms = fake.last_frame_sent.elapsed();
    return finished.takeFirst().at(0).value<RunSummary>();
  }

  Recording recording() {
    Recording rec;
    QString err;
    if (!read_recording(dir.filePath(QStringLiteral("r.csv")), rec, err)) qWarning("%s", qPrintable(err));
    return rec;
  }

 private slots:
  void everySampleArrivedIsComplete() {
    ScriptedTarget fake;
    const RunSummary s = run(fake);
    QCOMPARE(s.end, QStringLiteral("completed"));
    QVERIFY(s.end_confirmed);
    QCOMPARE(s.samples, std::uint64_t{20});
    QCOMPARE(s.samples_expected, std::uint64_t{20});
    QCOMPARE(s.samples_missing, std::uint64_t{0});
    QCOMPARE(s.lost_frames, std::uint64_t{0});
    QVERIFY(s.complete());
    const Recording rec = recording();
    QCOMPARE(rec.format, 2);
    QCOMPARE(rec.first_tick, std::optional<std::uint64_t>{kFirstTick});
    QVERIFY(rec.end.has_value());
    QCOMPARE(rec.end->samples_missing, std::uint64_t{0});
    QCOMPARE(rec.t_s.front(), 0.0);
  }

  void lostFirstFrameKeepsTimeZeroAndIsCounted() {
    ScriptedTarget fake;
    fake.lose = {0};
    const RunSummary s = run(fake);
    QCOMPARE(s.end, QStringLiteral("completed"));
    QCOMPARE(s.samples, std::uint64_t{16});
    QCOMPARE(s.samples_missing, std::uint64_t{4});
    QCOMPARE(s.lost_frames, std::uint64_t{1});  // no sequence gap shows it: RUN_END does
    QVERIFY(!s.complete());
    QCOMPARE(s.first_tick, kFirstTick);
    const Recording rec = recording();
    QCOMPARE(rec.ticks.front(), kFirstTick + kPerFrame);
    QCOMPARE(rec.t_s.front(),
             static_cast<double>(kPerFrame) / 5000.0);  // not 0: t = 0 is the run's first tick
    QVERIFY(rec.end.has_value());
    QCOMPARE(rec.end->samples_missing, std::uint64_t{4});
    QCOMPARE(rec.end->frames_lost, std::uint64_t{1});
  }

  void lostLastFramesAreCounted() {
    ScriptedTarget fake;
    fake.lose = {3, 4};
    fake.lose_end_status = true;  // and the end STATUS: RUN_END alone ends the run
    const RunSummary s = run(fake);
    QCOMPARE(s.end, QStringLiteral("completed"));
    QCOMPARE(s.samples, std::uint64_t{12});
    QCOMPARE(s.samples_missing, std::uint64_t{8});
    QCOMPARE(s.lost_frames, std::uint64_t{2});
    QCOMPARE(s.last_tick, kFirstTick + 19);
    QVERIFY(!s.complete());
  }

  void lostEndOfRunStillEndsTheRun() {
    // Neither the end STATUS nor the first RUN_END arrive; the next heartbeat echo brings a repeat.
    ScriptedTarget fake;
    fake.lose_end_status = fake.lose_run_end = true;
    fake.run_end_on_heartbeat = true;
    qint64 after_ms = -1;
    const RunSummary s = run(fake, {}, 5000, &after_ms);
    QCOMPARE(s.end, QStringLiteral("completed"));
    QVERIFY(s.complete());
    // Within a heartbeat period or so; 1 s is the requirement (a loaded machine stays well inside).
    QVERIFY2(after_ms >= 0 && after_ms < 1000, qPrintable(QString::number(after_ms)));
  }

  void endStatusWithoutRunEndEndsUnconfirmed() {
    ScriptedTarget fake;
    fake.lose_run_end = true;
    LinkOptions o;
    o.run_end_timeout_ms = 200;
    const RunSummary s = run(fake, o);
    QVERIFY2(s.end.startsWith(QStringLiteral("completed (end not confirmed")), qPrintable(s.end));
    QVERIFY(!s.end_confirmed);
    QVERIFY(!s.complete());
    const Recording rec = recording();
    QVERIFY(rec.end.has_value());
    QVERIFY(!rec.end->confirmed);
  }

  void lostStartAnswerDerivesTimeZeroFromTheSequence() {
    ScriptedTarget fake;
    fake.lose_start_answer = true;
    fake.lose = {0};
    const RunSummary s = run(fake);
    QCOMPARE(s.first_tick, kFirstTick);  // frame 1's tick - 1 x 4 samples
    QCOMPARE(s.samples_missing, std::uint64_t{4});
    QCOMPARE(recording().t_s.front(), static_cast<double>(kPerFrame) / 5000.0);
  }
};

QTEST_GUILESS_MAIN(TestLinkRuns)
#include "test_link_runs.moc"
