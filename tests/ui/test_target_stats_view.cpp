// The Target panel's Execution group (ui/target_stats_view.h), headless: what it shows for a
// microcontroller's STATS, for smc-target's, for a target that reports none, and in the panel once
// a STATS has come over the link from a fake target.
#include <QComboBox>
#include <QLabel>
#include <QProgressBar>
#include <QSignalSpy>
#include <QTest>
#include <array>

#include "hardware/protocol/schema.h"
#include "tests/support/fake_target_server.h"
#include "ui/main_window.h"
#include "ui/target_panel.h"
#include "ui/target_stats_view.h"

using namespace smc;
using smc::ui::TargetStatsView;

namespace {

QString text(const TargetStatsView& v, const char* key) {
  QLabel* l = v.valueLabel(QString::fromLatin1(key));
  return l ? l->text() : QStringLiteral("<no label %1>").arg(QString::fromLatin1(key));
}

protocol::TargetStats m4f_stats() {
  protocol::TargetStats s;
  s.clock_Hz = 168000000;  // 168 MHz, 10 kHz interrupt: 5040 cycles = 30 us = 30 %
  s.control_Hz = 10000;
  s.control_ticks = 42;
  s.cycles_mean = 5040;
  s.cycles_max = 8400;
  s.cycles_last = 4200;
  s.jitter_max_cycles = 84;
  s.stack_used_bytes = 1024;
  s.stack_size_bytes = 4096;
  return s;
}

// Just enough of a target for the panel: HELLO and the channel header, HEARTBEAT echoed, and one
// canned STATS for every GET_STATS.
class StatsTarget : public test::FakeTargetServer {
 public:
  void on_frame(const protocol::Frame& f) override {
    using protocol::MsgType;
    switch (static_cast<MsgType>(f.type)) {
      case MsgType::hello: {
        protocol::Hello h;
        h.role = protocol::Role::target;
        h.schema_hash = protocol::schema_hash();
        h.tick_Hz = 10000;
        h.firmware_id.assign("stats fake");
        send(h);
        protocol::TelemetryHeader th;
        th.channel_count = 1;
        th.channels[0].name.assign("theta_err");
        th.channels[0].unit.assign("rad");
        send(th);
        send(protocol::AuthChallenge{});  // no key, not required: a v3 target on a local link
        return;
      }
      case MsgType::heartbeat: {
        protocol::Heartbeat hb;
        if (protocol::decode_message(f, hb) == protocol::DecodeStatus::ok) send(hb);
        return;
      }
      case MsgType::get_stats:
        send(stats);
        return;
      default:
        return;
    }
  }

  protocol::TargetStats stats = m4f_stats();
};

}  // namespace

class TestTargetStatsView : public QObject {
  Q_OBJECT
 private slots:
  void a_microcontroller_profile() {
    TargetStatsView v;
    v.show();
    QCOMPARE(text(v, "load"), QStringLiteral("-"));
    protocol::TargetStats s = m4f_stats();
    v.show_stats(s);
    QCOMPARE(v.stats_received(), 1);
    QVERIFY2(text(v, "rate").contains("10000 Hz") && text(v, "rate").contains("100 µs a tick") &&
                 text(v, "rate").contains("42 ticks"),
             qPrintable(text(v, "rate")));
    QCOMPARE(text(v, "cost"), QStringLiteral("5040 / 8400 / 4200 cycles = 30.0 / 50.0 / 25.0 µs"));
    QCOMPARE(text(v, "load"), QStringLiteral("mean 30.0 %, max 50.0 %"));
    QCOMPARE(v.loadBar()->value(), 30);
    QCOMPARE(v.loadBar()->format(), QStringLiteral("30.0 %"));
    QCOMPARE(text(v, "overruns"), QStringLiteral("0"));
    QVERIFY(v.valueLabel("overruns")->styleSheet().isEmpty());
    QCOMPARE(text(v, "jitter"), QStringLiteral("0.50 µs (84 cycles)"));
    QCOMPARE(text(v, "stack"), QStringLiteral("1024 of 4096 bytes (25.0 %)"));
    QCOMPARE(text(v, "dropped"), QStringLiteral("0 frames"));
    // Tooltips say what the numbers are, and that QEMU counts instructions.
    QVERIFY(v.valueLabel("cost")->toolTip().contains("instructions"));
    QVERIFY(v.loadBar()->toolTip().contains("QEMU"));
    QVERIFY(v.valueLabel("overruns")->toolTip().contains("next one was due"));

    // Overruns and dropped frames are highlighted; a max load at 100 % turns the bar red.
    s.overruns = 3;
    s.telemetry_dropped = 7;
    s.cycles_max = 16800;
    v.show_stats(s);
    QCOMPARE(text(v, "overruns"), QStringLiteral("3"));
    QVERIFY(v.valueLabel("overruns")->styleSheet().contains("#b00000"));
    QVERIFY(v.valueLabel("dropped")->styleSheet().contains("#b00000"));
    QVERIFY(v.loadBar()->styleSheet().contains("chunk"));
    QCOMPARE(text(v, "load"), QStringLiteral("mean 30.0 %, max 100.0 %"));
    if (const QString shot = qEnvironmentVariable("SMC_STATS_VIEW_SCREENSHOT"); !shot.isEmpty()) {
      v.resize(300, v.heightForWidth(300) > 0 ? v.heightForWidth(300) : v.sizeHint().height());
      QVERIFY(v.grab().save(shot));
    }

    v.clear();
    QCOMPARE(v.stats_received(), 0);
    QCOMPARE(text(v, "overruns"), QStringLiteral("-"));
    QVERIFY(v.valueLabel("overruns")->styleSheet().isEmpty());
  }

  void smc_target_and_a_target_without_a_profile() {
    TargetStatsView v;
    protocol::TargetStats s;
    s.clock_Hz = 1000000000;
    s.control_Hz = 5000;
    s.control_ticks = 10000;
    s.cycles_mean = 2000;
    s.cycles_max = 40000;
    s.cycles_last = 1800;
    v.show_stats(s);
    QCOMPARE(text(v, "cost"), QStringLiteral("2000 / 40000 / 1800 ns = 2.00 / 40.0 / 1.80 µs"));
    QCOMPARE(text(v, "load"), QStringLiteral("mean 1.0 %, max 20.0 %"));
    QCOMPARE(text(v, "jitter"), QStringLiteral("not reported"));
    QCOMPARE(text(v, "stack"), QStringLiteral("not reported"));
    // Before the first run smc-target has no cost yet.
    v.show_stats(protocol::TargetStats{1000000000, 5000});
    QCOMPARE(text(v, "cost"), QStringLiteral("not reported"));
    QCOMPARE(text(v, "load"), QStringLiteral("not reported"));
    QCOMPARE(v.loadBar()->format(), QStringLiteral("not reported"));

    v.show_unavailable(QStringLiteral("the target does not report its execution profile"));
    for (const char* key : {"rate", "cost", "load", "overruns", "jitter", "stack", "dropped"})
      QCOMPARE(text(v, key), QStringLiteral("not reported"));
    QVERIFY(text(v, "note").contains("does not report"));
  }

  void the_panel_shows_a_stats_from_the_link() {
    StatsTarget target;
    ui::MainWindow w(false);
    w.set_quiet(true);
    w.show();
    ui::TargetPanel* p = w.targetPanel();
    QVERIFY(p && p->statsView());
    TargetStatsView* v = p->statsView();
    QVERIFY(!v->isEnabled());  // not connected
    p->endpointCombo()->setCurrentText(QStringLiteral("127.0.0.1:%1").arg(target.server.serverPort()));
    QVERIFY(p->connect_target());
    QTRY_COMPARE_WITH_TIMEOUT(p->state(), hardware::LinkState::ready, 10000);
    QTRY_VERIFY_WITH_TIMEOUT(v->stats_received() > 0, 5000);
    QVERIFY(v->isEnabled());
    QCOMPARE(text(*v, "load"), QStringLiteral("mean 30.0 %, max 50.0 %"));
    QCOMPARE(text(*v, "stack"), QStringLiteral("1024 of 4096 bytes (25.0 %)"));
    // Polled: the next one shows a change.
    target.stats.overruns = 1;
    QTRY_COMPARE_WITH_TIMEOUT(text(*v, "overruns"), QStringLiteral("1"), 5000);
    p->disconnect_target();
    QTRY_COMPARE_WITH_TIMEOUT(p->state(), hardware::LinkState::disconnected, 5000);
    QVERIFY(!v->isEnabled());
    QCOMPARE(text(*v, "overruns"), QStringLiteral("1"));  // the last profile stays, greyed
  }
};

QTEST_MAIN(TestTargetStatsView)
#include "test_target_stats_view.moc"
