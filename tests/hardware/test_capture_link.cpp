// The triggered capture end to end: the host driver (TargetLink::arm_capture, capture_received)
// against the real virtual target smc-target, over a socat pty pair (test_capture_pty) or TCP
// (test_capture_tcp, the same source built with SMC_LINK_TCP). A step reference with telemetry
// decimated by 10: the capture holds every tick around the step, with the pre-trigger count asked
// for, its trigger sample crossing the level, each sample equal to the telemetry sample of its tick;
// its CSV reads back as a recording with t = 0 at the trigger. Also: the refusals the host and the
// target give, each naming the field.
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>
#include <map>

#include "hardware/target_link.h"
#include "hardware/telemetry_recorder.h"
#include "link_fixture.h"
#include "model/scenario_io.h"

using namespace smc;
using namespace smc::hardware;

#ifdef SMC_LINK_TCP
constexpr bool kTcp = true;
#else
constexpr bool kTcp = false;
#endif

namespace {

model::Scenario step_scenario() {
  auto r = model::load_scenario_file(SMC_PAPER_SCENARIO);
  auto* s = std::get_if<model::Scenario>(&r);
  if (!s) qFatal("cannot load %s", SMC_PAPER_SCENARIO);
  s->reference.ref_kind = static_cast<control::real_t>(static_cast<int>(control::ReferenceKind::step));
  s->reference.step_rad = 1;
  s->reference.step_t0_s = static_cast<control::real_t>(0.1);
  return *s;
}

int channel_index(const TargetLink& l, const QString& name) {
  for (int c = 0; c < l.channels().size(); ++c)
    if (l.channels()[c].name == name) return c;
  return -1;
}

}  // namespace

class TestCaptureLink : public QObject {
  Q_OBJECT

  std::unique_ptr<test::LinkFixture> fx;
  std::unique_ptr<TargetLink> link;

  bool connect_link() {
    link = std::make_unique<TargetLink>();
    link->connect_to(fx->endpoint(), LinkOptions{});
    (void)QTest::qWaitFor(
        [this] { return link->state() == LinkState::ready || link->state() == LinkState::disconnected; },
        40000);
    return link->state() == LinkState::ready;
  }

  /// Arms, and waits for the target's answer; the answer's result.
  protocol::CommandResult arm(const CaptureRequest& req, QString* failure = nullptr) {
    QSignalSpy status(link.get(), &TargetLink::capture_status);
    QSignalSpy failed(link.get(), &TargetLink::capture_failed);
    link->arm_capture(req);
    const auto answered = [&] {
      for (const auto& args : status)
        if (args.at(0).value<protocol::CaptureStatus>().answers ==
            static_cast<std::uint8_t>(protocol::MsgType::capture_arm))
          return true;
      return false;
    };
    (void)QTest::qWaitFor([&] { return answered() || !failed.isEmpty(); }, 5000);
    if (!failed.isEmpty() && failure) *failure = failed.first().at(0).toString();
    for (const auto& args : status) {
      const auto st = args.at(0).value<protocol::CaptureStatus>();
      if (st.answers == static_cast<std::uint8_t>(protocol::MsgType::capture_arm)) return st.result;
    }
    return protocol::CommandResult::unknown_message;  // no answer
  }

 private slots:
  void init() {
    if (!kTcp && !test::LinkFixture::have_socat())
      QSKIP("socat is not installed (scripts/deps.sh installs it)");
    fx = std::make_unique<test::LinkFixture>(kTcp);
  }
  void cleanup() {
    link.reset();
    fx.reset();
  }

  void every_tick_around_a_step_with_decimated_telemetry() {
    QCOMPARE(fx->start({QStringLiteral("--speed"), QStringLiteral("4")}), QString());
    QVERIFY(connect_link());
    const int ref = channel_index(*link, QStringLiteral("theta_ref"));
    QVERIFY(ref >= 0);
    CaptureRequest req;
    req.channel = QStringLiteral("theta_ref");
    req.level = 0.5;
    req.pre_samples = 100;
    req.post_samples = 400;
    QCOMPARE(arm(req), protocol::CommandResult::ok);

    std::map<std::uint64_t, std::vector<double>> telemetry;  // tick -> the channels
    connect(link.get(), &TargetLink::telemetry_received, this, [&](const TelemetryBlock& b) {
      for (int i = 0; i < b.sample_count; ++i) {
        std::vector<double> row(static_cast<std::size_t>(b.channel_count));
        for (int c = 0; c < b.channel_count; ++c) row[static_cast<std::size_t>(c)] = b.value(i, c);
        telemetry[b.first_tick + static_cast<std::uint64_t>(i) * b.decimation] = row;
      }
    });
    QSignalSpy captures(link.get(), &TargetLink::capture_received);
    QSignalSpy started(link.get(), &TargetLink::run_started);
    QSignalSpy finished(link.get(), &TargetLink::run_finished);
    const model::Scenario s = step_scenario();
    RunRequest run;
    run.controller = s.controller;
    run.reference = s.reference;
    run.decimation = 10;
    run.duration_ticks = 2000;  // 0.4 s at 5 kHz
    link->start_run(run);
    QTRY_VERIFY_WITH_TIMEOUT(!finished.isEmpty() && !captures.isEmpty(), 20000);
    QCOMPARE(finished.first().at(0).value<RunSummary>().end, QStringLiteral("completed"));
    const std::uint64_t first_tick = started.first().at(0).value<std::uint64_t>();
    const CaptureResult c = captures.first().at(0).value<CaptureResult>();

    QVERIFY(c.complete());
    QCOMPARE(c.total_samples, 500);
    QCOMPARE(c.pre_samples, 100);
    QCOMPARE(c.cause, protocol::CaptureCause::level);
    QCOMPARE(c.trigger_tick, first_tick + 500);  // the step at 0.1 s
    // The trigger sample crosses the level; every tick is there (telemetry has every tenth).
    QVERIFY(c.value(99, ref) < 0.5 && c.value(100, ref) >= 0.5);
    int matched = 0;
    for (int k = 0; k < c.total_samples; ++k) {
      const auto it = telemetry.find(c.tick(k));
      if (it == telemetry.end()) continue;
      for (int ch = 0; ch < c.channel_count; ++ch)
        QCOMPARE(c.value(k, ch), it->second[static_cast<std::size_t>(ch)]);
      ++matched;
    }
    QCOMPARE(matched, 50);  // one in ten of the capture's ticks is a telemetry sample
    QCOMPARE(telemetry.size(), std::size_t{200});

    // The file: a recording with t = 0 at the trigger, and the trigger in its first line.
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("capture.csv"));
    QCOMPARE(write_capture_csv(path, c, link->channels(), link->target()), QString());
    Recording rec;
    QString error;
    QVERIFY2(read_recording(path, rec, error), qPrintable(error));
    QCOMPARE(rec.ticks.size(), std::size_t{500});
    QCOMPARE(rec.t_s[100], 0.0);
    QCOMPARE(rec.t_s[0], -100.0 / 5000.0);
    QCOMPARE(rec.columns[static_cast<std::size_t>(ref)][100], c.value(100, ref));
    QVERIFY(rec.end && rec.end->end == QLatin1String("completed") && rec.end->samples_missing == 0);
    QFile f(path);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QVERIFY(
        f.readLine().contains("capture 1, trigger \"theta_ref rising 0.5 (single)\", cause level, pre 100"));
  }

  void refusals_name_the_field() {
    QCOMPARE(fx->start(), QString());
    QVERIFY(connect_link());
    CaptureRequest req;
    req.channel = QStringLiteral("no_such");
    QString why;
    QCOMPARE(arm(req, &why), protocol::CommandResult::unknown_message);  // refused on the host, nothing sent
    QVERIFY2(why.contains(QStringLiteral("channel = 'no_such'")), qPrintable(why));
    req.channel = QStringLiteral("theta");
    req.pre_samples = 9000;  // the target holds 8192 (smc-target)
    req.post_samples = 10;
    why.clear();
    QCOMPARE(arm(req, &why), protocol::CommandResult::invalid_value);
    QVERIFY2(why.contains(QStringLiteral("holds 8192")), qPrintable(why));
    why.clear();
    QCOMPARE(arm(req, &why), protocol::CommandResult::unknown_message);  // now known on the host
    QVERIFY2(why.contains(QStringLiteral("pre = 9000")), qPrintable(why));
  }
};

QTEST_GUILESS_MAIN(TestCaptureLink)
#include "test_capture_link.moc"
