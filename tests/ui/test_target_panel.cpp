// The Target dock driven as a user would, headless, against the real virtual target (smc-target over
// TCP, started by tests/hardware/link_fixture.h): connect, counters and the byte inspector, gain
// uploads (a refusal with rollback, a local refusal, a success), a hardware run that lands in the run
// list and the plots live and, at its end, equals the same scenario simulated from the GUI.
#include <QCheckBox>
#include <QComboBox>
#include <QDockWidget>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTcpServer>
#include <QTest>
#include <cmath>

#include "../hardware/link_fixture.h"
#include "hardware/protocol/params.h"
#include "ui/main_window.h"
#include "ui/plot_panels.h"
#include "ui/run_feed.h"
#include "ui/run_list_model.h"
#include "ui/scenario_panel.h"
#include "ui/target_capture_box.h"
#include "ui/target_panel.h"
#include "ui/target_run_source.h"
#include "ui/target_stats_view.h"

using smc::hardware::LinkState;
using smc::hardware::UploadResult;
using smc::ui::MainWindow;
using smc::ui::TargetPanel;

namespace {

void type_into(QLineEdit* e, const QString& text) {
  e->selectAll();
  QTest::keyClick(e, Qt::Key_Backspace);
  QTest::keyClicks(e, text);
}

void type_into(MainWindow& w, const char* key, const QString& text) {
  QLineEdit* e = w.scenarioPanel()->findChild<QLineEdit*>(QString::fromLatin1(key));
  QVERIFY2(e, key);
  type_into(e, text);
}

/// Clicks Apply and returns what the driver answered.
UploadResult click_apply(TargetPanel* p) {
  QSignalSpy spy(p, &TargetPanel::uploadFinished);
  QTest::mouseClick(p->applyButton(), Qt::LeftButton);
  if (spy.isEmpty() && !spy.wait(20000)) return {};
  return spy.takeFirst().at(0).value<UploadResult>();
}

bool connect_panel(TargetPanel* p, const QString& endpoint) {
  type_into(p->endpointCombo()->lineEdit(), endpoint);
  QTest::mouseClick(p->connectButton(), Qt::LeftButton);
  return QTest::qWaitFor([p] { return p->state() == LinkState::ready; }, 30000);
}

}  // namespace

class TestTargetPanel : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);  // recordings go to a test location, not the user's
  }

  void connect_upload_run_and_compare_with_simulation() {
    smc::test::LinkFixture fx(true);
    // Generous timeouts on both ends: this checks the GUI, not link timing (tests/hardware does),
    // and the test machine may be shared and loaded.
    QCOMPARE(fx.start({QStringLiteral("--speed"), QStringLiteral("2"), QStringLiteral("--watchdog-ms"),
                       QStringLiteral("2000")}),
             QString());
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    TargetPanel* p = w.targetPanel();
    QVERIFY(p);
    // The link's transitions, for the log of a failure.
    connect(p, &TargetPanel::stateChanged, this, [](LinkState s, const QString& why) {
      qInfo("link %s: %s", smc::hardware::describe(s), qPrintable(why));
    });
    QVERIFY(w.targetAction());
    w.targetAction()->setChecked(true);
    w.findChild<QDockWidget*>("targetDock")->raise();  // its tab (tabified with Cursors) in front

    // Connect: state ready, identity, counters, raw bytes.
    QVERIFY(!p->startButton()->isEnabled());
    QCOMPARE(p->linkTimeoutSpin()->value(),
             smc::hardware::LinkOptions{}.silence_timeout_ms);  // the driver's default
    p->linkTimeoutSpin()->setValue(2000);
    QVERIFY(connect_panel(p, QStringLiteral("127.0.0.1:%1").arg(fx.endpoint().tcp_port)));
    QVERIFY2(p->stateLabel()->text().contains("ready"), qPrintable(p->stateLabel()->text()));
    QVERIFY(p->endpointErrorLabel()->text().contains("TCP 127.0.0.1"));
    QTRY_VERIFY_WITH_TIMEOUT(p->identityLabel()->text().contains("5000 Hz"), 5000);
    QVERIFY2(p->identityLabel()->text().contains("smc-target") &&
                 p->identityLabel()->text().contains("12 plotted"),
             qPrintable(p->identityLabel()->text()));
    QTRY_VERIFY_WITH_TIMEOUT(p->counterLabel("frames")->text().toInt() > 0, 5000);
    QTRY_VERIFY_WITH_TIMEOUT(p->counterLabel("rtt")->text() != "-", 5000);
    QVERIFY(p->counterLabel("bytes_tx")->text().toLongLong() > 0);
    QCOMPARE(p->counterLabel("crc_errors")->text(), QStringLiteral("0"));
    QTest::mouseClick(p->findChild<QPushButton*>("targetInspectorRefresh"), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(p->inspector()->toPlainText().contains("A5 5A"), 5000);  // a frame's marker
    QVERIFY(p->inspector()->toPlainText().contains(" RX "));
    QVERIFY(p->inspector()->isReadOnly());
    QVERIFY(p->startButton()->isEnabled());

    // A refusal by the target: the drive's current-loop rate is fixed there (read_only); the gains
    // written before it are restored.
    type_into(w, "f_current_Hz", "20000");
    QVERIFY2(w.scenarioPanel()->valid(), qPrintable(w.scenarioPanel()->errors().join('\n')));
    p->driveParamsBox()->setChecked(true);
    UploadResult r = click_apply(p);
    QVERIFY2(!r.ok && r.rolled_back, qPrintable(r.message));
    QVERIFY2(r.message.contains("f_current_Hz") && r.message.contains("restored"), qPrintable(r.message));
    QVERIFY(r.refused.has_value());
    QVERIFY(p->uploadLabel()->text().contains("rolled back"));
    QVERIFY2(w.statusBar()->currentMessage().contains("f_current_Hz"),
             qPrintable(w.statusBar()->currentMessage()));
    p->driveParamsBox()->setChecked(false);
    type_into(w, "f_current_Hz", "10000");

    // A refusal before anything is sent: an out-of-range value (validated locally by the driver).
    smc::protocol::ParamId w_id{};
    QVERIFY(smc::protocol::find_param("hosm_W", w_id));
    {
      QSignalSpy spy(p, &TargetPanel::uploadFinished);
      p->apply_params({{w_id, -1.0}});
      QTRY_VERIFY_WITH_TIMEOUT(!spy.isEmpty(), 10000);
      r = spy.takeFirst().at(0).value<UploadResult>();
      QVERIFY2(!r.ok && r.message.contains("nothing sent"), qPrintable(r.message));
      QCOMPARE(r.written, 0);
    }
    // An invalid scenario is not uploaded at all.
    type_into(w, "hosm_W", "-1");
    r = click_apply(p);
    QVERIFY2(!r.ok && r.message.contains("invalid"), qPrintable(r.message));

    // Tuned gains, with read-back.
    type_into(w, "hosm_W", "6.5");
    type_into(w, "hosm_lambda", "0.2");
    QVERIFY(w.scenarioPanel()->valid());
    r = click_apply(p);
    QVERIFY2(r.ok, qPrintable(r.message));
    QVERIFY2(r.message.contains("written and read back"), qPrintable(r.message));
    QVERIFY(p->uploadLabel()->text().contains("written and read back"));

    // A hardware run: into the run list, live into the plots, complete at the end.
    QSignalSpy started(p, &TargetPanel::hardwareRunStarted);
    QSignalSpy fed(w.runFeed(), &smc::ui::RunFeed::runBegun);  // the one path of every source
    // Live: after each batch, the run's sample count and its points in the first panel.
    std::vector<std::pair<std::size_t, int>> live;
    connect(p, &TargetPanel::hardwareSamples, this,
            [&w, &live](int rid, const std::vector<smc::model::Sample>&) {
              const smc::ui::Run* run = w.runs()->find(rid);
              const auto graphs = w.plots()->main_figure()->graphs(rid, 0);
              if (run && !graphs.empty()) live.emplace_back(run->samples.size(), graphs.front()->dataCount());
            });
    QSignalSpy finished(p, &TargetPanel::hardwareRunFinished);
    QCOMPARE(p->decimationSpin()->value(), 1);
    QVERIFY(p->recordBox()->isChecked());
    QTest::mouseClick(p->startButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(!started.isEmpty(), 10000);
    const int id = started.at(0).at(0).toInt();
    QCOMPARE(fed.size(), 1);
    QCOMPARE(fed.at(0).at(0).value<smc::ui::SampleSource*>(),
             static_cast<smc::ui::SampleSource*>(p->runSource()));
    QCOMPARE(fed.at(0).at(1).toInt(), id);
    const smc::ui::Run* hw = w.runs()->find(id);
    QVERIFY(hw);
    QVERIFY(hw->hardware);
    QVERIFY2(hw->name.startsWith("HW hosm") && hw->name.contains("W=6.5"), qPrintable(hw->name));
    const int row = static_cast<int>(w.runs()->runs().size()) - 1;
    QCOMPARE(w.runs()->data(w.runs()->index(row, smc::ui::RunListModel::kState), Qt::DisplayRole).toString(),
             QStringLiteral("running on target"));
    QVERIFY(!hw->complete);
    QTRY_VERIFY_WITH_TIMEOUT(!finished.isEmpty(), 30000);
    // Samples reached the run and its graphs in several batches while the run was going.
    QVERIFY2(live.size() >= 2, qPrintable(QString::number(live.size())));
    QVERIFY2(live.front().first > 0 && live.front().first < 10000,
             qPrintable(QString::number(live.front().first)));
    for (const auto& [samples, points] : live) QCOMPARE(static_cast<std::size_t>(points), samples);
    QCOMPARE(finished.at(0).at(0).toInt(), id);
    QVERIFY(hw->complete);
    QVERIFY2(hw->end_reason.isEmpty(), qPrintable(hw->end_reason));
    QCOMPARE(hw->samples.size(), std::size_t{10000});
    QCOMPARE(hw->metrics.samples, 10000L);
    QCOMPARE(w.plots()->main_figure()->graphs(id, 0).front()->dataCount(), 10000);
    QCOMPARE(w.runs()->data(w.runs()->index(row, smc::ui::RunListModel::kState), Qt::DisplayRole).toString(),
             QStringLiteral("done"));
    QCOMPARE(p->counterLabel("lost_frames")->text(), QStringLiteral("0"));
    // The recording: one CSV per run under the app's data dir, its path shown.
    const QString csv = p->recordingLabel()->full_text();
    QVERIFY2(csv.startsWith(p->recordings_dir()) && csv.endsWith(".csv"), qPrintable(csv));
    {
      QFile f(csv);
      QVERIFY2(f.open(QIODevice::ReadOnly), qPrintable(csv));
      const auto lines = f.readAll().count('\n');
      QVERIFY2(lines >= 10000, qPrintable(QString::number(lines)));  // a header and one line per sample
    }
    // The recording opened as a run (File > Open recording): the live run's samples and metrics exactly.
    {
      QSignalSpy begun(w.runFeed(), &smc::ui::RunFeed::runBegun);
      QCOMPARE(w.open_recording(csv), QString());
      QCOMPARE(begun.size(), 1);
      const smc::ui::Run* rec = w.runs()->find(begun.at(0).at(1).toInt());
      QVERIFY(rec && rec->complete && rec->hardware && rec != hw);
      QCOMPARE(rec->samples.size(), hw->samples.size());
      for (std::size_t k = 0; k < hw->samples.size(); ++k)
        for (const auto& c : smc::model::kSampleColumns) {
          const double a = rec->samples[k].*c.field, b = hw->samples[k].*c.field;
          QVERIFY2((std::isnan(a) && std::isnan(b)) || a == b, qPrintable(QString("sample %1 %2: %3 vs %4")
                                                                              .arg(k)
                                                                              .arg(c.name)
                                                                              .arg(a, 0, 'g', 17)
                                                                              .arg(b, 0, 'g', 17)));
        }
      for (const auto& f : smc::model::kMetricFields)
        QVERIFY2(rec->metrics.*f.field == hw->metrics.*f.field ||
                     (std::isnan(rec->metrics.*f.field) && std::isnan(hw->metrics.*f.field)),
                 f.key);  // the step metrics are NaN for the paper's reference
      QCOMPARE(rec->end_reason, hw->end_reason);
      w.runs()->remove(rec->id);
    }
    QVERIFY2(p->runLabel()->text().contains("completed"), qPrintable(p->runLabel()->text()));
    // The Execution group: smc-target's cost per tick (wall ns) and load after the run.
    const smc::ui::TargetStatsView* ex = p->statsView();
    QTRY_VERIFY_WITH_TIMEOUT(ex->valueLabel("load")->text().startsWith("mean "), 5000);
    QVERIFY2(ex->valueLabel("rate")->text().startsWith("5000 Hz"),
             qPrintable(ex->valueLabel("rate")->text()));
    QVERIFY2(ex->valueLabel("cost")->text().contains(" ns = "), qPrintable(ex->valueLabel("cost")->text()));
    QCOMPARE(ex->valueLabel("stack")->text(), QStringLiteral("not reported"));

    // The same scenario simulated from the GUI: the same samples (float tolerance: the link is f32).
    QSignalSpy sim_done(&w, &MainWindow::runFinished);
    w.runAction()->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(!sim_done.isEmpty(), 60000);
    const smc::ui::Run* sim = w.runs()->find(sim_done.at(0).at(0).toInt());
    QVERIFY(sim && sim->complete && !sim->hardware);
    QCOMPARE(sim->samples.size(), hw->samples.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < sim->samples.size(); ++k) {
      const auto& a = hw->samples[k];
      const auto& b = sim->samples[k];
      QVERIFY2(std::abs(a.t_s - b.t_s) < 1e-9, qPrintable(QString("t %1 vs %2").arg(a.t_s).arg(b.t_s)));
      const double err =
          std::abs(a.theta_err_rad - b.theta_err_rad) / (1e-6 + 1e-5 * std::abs(b.theta_err_rad));
      worst = std::max(worst, err);
    }
    QVERIFY2(worst <= 1.0, qPrintable(QString("worst theta_err mismatch %1 of the tolerance").arg(worst)));
    QVERIFY(std::abs(hw->metrics.theta_err_max_rad - sim->metrics.theta_err_max_rad) <=
            1e-6 + 1e-5 * sim->metrics.theta_err_max_rad);

    // For the docs: SMC_TARGET_PANEL_SCREENSHOT=docs/target-panel.png (the window, both runs overlaid).
    if (const QString shot = qEnvironmentVariable("SMC_TARGET_PANEL_SCREENSHOT"); !shot.isEmpty()) {
      QTest::mouseClick(p->findChild<QPushButton*>("targetInspectorRefresh"), Qt::LeftButton);
      QTest::qWait(300);
      if (auto* scroll = qobject_cast<QScrollArea*>(p->parentWidget()->parentWidget()))
        scroll->verticalScrollBar()->setValue(0);  // the connection group in view
      QVERIFY(w.screenshot().save(shot));
    }

    QTest::mouseClick(p->disconnectButton(), Qt::LeftButton);
    QTRY_COMPARE_WITH_TIMEOUT(p->state(), LinkState::disconnected, 5000);
    QVERIFY(p->stateLabel()->text().contains("disconnected"));
    QVERIFY(p->connectButton()->isEnabled());
  }

  // The Capture group: armed on theta_ref, a run with telemetry decimated by 10; the capture (every
  // tick around the trigger) is written to the recordings folder and shown as a run beside the HW run.
  void a_capture_is_shown_as_a_run_with_every_tick() {
    smc::test::LinkFixture fx(true);
    QCOMPARE(fx.start({QStringLiteral("--speed"), QStringLiteral("4"), QStringLiteral("--watchdog-ms"),
                       QStringLiteral("2000")}),
             QString());
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    TargetPanel* p = w.targetPanel();
    smc::ui::CaptureBox* cap = p->captureBox();
    QVERIFY(cap);
    QVERIFY(!cap->armButton()->isEnabled());  // no link yet
    QVERIFY(connect_panel(p, QStringLiteral("127.0.0.1:%1").arg(fx.endpoint().tcp_port)));
    QTRY_VERIFY_WITH_TIMEOUT(cap->channelCombo()->count() == 12, 5000);
    QCOMPARE(cap->channelCombo()->currentText(), QStringLiteral("theta_ref"));
    cap->levelSpin()->setValue(0.5);
    cap->preSpin()->setValue(100);
    cap->postSpin()->setValue(400);
    QVERIFY(cap->armButton()->isEnabled());
    QTest::mouseClick(cap->armButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(cap->statusLabel()->text().contains("armed"), 5000);
    QVERIFY(cap->forceButton()->isEnabled());
    p->decimationSpin()->setValue(10);
    QSignalSpy shown(cap, &smc::ui::CaptureBox::captureShown);
    QSignalSpy begun(w.runFeed(), &smc::ui::RunFeed::runBegun);
    QVERIFY(p->start_hardware_run());
    QTRY_VERIFY_WITH_TIMEOUT(!shown.isEmpty(), 20000);
    const QString path = shown.first().at(0).toString();
    QVERIFY2(path.startsWith(p->recordings_dir()) && path.contains("capture-"), qPrintable(path));
    QVERIFY2(cap->statusLabel()->text().contains("500 samples"), qPrintable(cap->statusLabel()->text()));
    QCOMPARE(begun.size(), 2);  // the HW run, then the capture
    const smc::ui::Run* rec = w.runs()->find(begun.at(1).at(1).toInt());
    QVERIFY(rec);
    QVERIFY2(rec->name.startsWith("REC capture-"), qPrintable(rec->name));
    QCOMPARE(rec->samples.size(), std::size_t{500});
    const double t0 = smc::model::start_time_s(w.scenarioPanel()->scenario());
    const double dt = 1.0 / 5000.0;  // every tick: the HW run's telemetry has every tenth
    for (std::size_t k = 1; k < rec->samples.size(); ++k)
      QVERIFY(std::abs(rec->samples[k].t_s - rec->samples[k - 1].t_s - dt) < 1e-9);
    QVERIFY(std::abs(rec->samples[100].t_s - t0) < 1e-12);  // t = 0 at the trigger
    QVERIFY(rec->samples[99].theta_ref_rad < 0.5 && rec->samples[100].theta_ref_rad >= 0.5);
    QTRY_VERIFY_WITH_TIMEOUT(p->hardware_run() < 0, 20000);
    const smc::ui::Run* hw = w.runs()->find(begun.at(0).at(1).toInt());
    QVERIFY(hw && hw->samples.size() > 1);
    QVERIFY(std::abs(hw->samples[1].t_s - hw->samples[0].t_s - 10 * dt) < 1e-9);
  }

  void a_run_ended_by_a_lost_link_is_kept_with_the_reason() {
    smc::test::LinkFixture fx(true);
    QCOMPARE(fx.start({QStringLiteral("--speed"), QStringLiteral("1"), QStringLiteral("--watchdog-ms"),
                       QStringLiteral("2000")}),
             QString());  // a 2 s run; the watchdog out of the way (only the kill may end it)
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    TargetPanel* p = w.targetPanel();
    p->recordBox()->setChecked(false);
    p->linkTimeoutSpin()->setValue(2000);  // a closed socket is noticed at once anyway
    QVERIFY(connect_panel(p, QStringLiteral("127.0.0.1:%1").arg(fx.endpoint().tcp_port)));
    QSignalSpy started(p, &TargetPanel::hardwareRunStarted);
    QSignalSpy finished(p, &TargetPanel::hardwareRunFinished);
    QVERIFY(p->start_hardware_run());
    QTRY_VERIFY_WITH_TIMEOUT(!started.isEmpty(), 10000);
    const int id = started.at(0).at(0).toInt();
    QTRY_VERIFY_WITH_TIMEOUT(w.runs()->find(id)->samples.size() > 500, 10000);
    fx.kill_target();
    QTRY_VERIFY_WITH_TIMEOUT(!finished.isEmpty(), 10000);
    const smc::ui::Run* hw = w.runs()->find(id);
    QVERIFY(hw && hw->complete);
    QVERIFY2(hw->end_reason.startsWith("link lost"), qPrintable(hw->end_reason));
    QVERIFY(hw->samples.size() > 500 && hw->samples.size() < 10000);
    QCOMPARE(hw->metrics.samples, static_cast<long>(hw->samples.size()));
    const int row = static_cast<int>(w.runs()->runs().size()) - 1;
    QCOMPARE(w.runs()->data(w.runs()->index(row, smc::ui::RunListModel::kState), Qt::DisplayRole).toString(),
             hw->end_reason);
    QVERIFY(p->recordingLabel()->full_text().contains("not recorded"));
    QTRY_COMPARE_WITH_TIMEOUT(p->state(), LinkState::disconnected, 5000);
    QVERIFY(!p->stopButton()->isEnabled());
  }

  void a_closed_port_shows_the_error_and_stays_disconnected() {
    quint16 port = 0;
    {
      QTcpServer probe;  // a port that was free a moment ago: nothing listens there now
      QVERIFY(probe.listen(QHostAddress::LocalHost));
      port = probe.serverPort();
    }
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    TargetPanel* p = w.targetPanel();
    QSignalSpy states(p, &TargetPanel::stateChanged);
    type_into(p->endpointCombo()->lineEdit(), QStringLiteral("localhost:%1").arg(port));
    QTest::mouseClick(p->connectButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(states.size() >= 2 && p->state() == LinkState::disconnected, 10000);
    QVERIFY(!p->state_reason().isEmpty());
    const QString label = p->stateLabel()->text();
    QVERIFY2(label.contains("disconnected") && label.contains(p->state_reason().toHtmlEscaped()),
             qPrintable(label));
    QVERIFY(p->connectButton()->isEnabled());
    QVERIFY(!p->startButton()->isEnabled());
    QVERIFY(!p->applyButton()->isEnabled());
    qInfo("closed port: %s", qPrintable(p->state_reason()));
  }

  void a_malformed_endpoint_is_refused_with_its_reason() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    TargetPanel* p = w.targetPanel();
    QSignalSpy states(p, &TargetPanel::stateChanged);
    type_into(p->endpointCombo()->lineEdit(), QStringLiteral("localhost:99999"));
    QVERIFY2(p->endpointErrorLabel()->text().contains("not in 1..65535"),
             qPrintable(p->endpointErrorLabel()->text()));
    QVERIFY(!p->connect_target());
    QVERIFY(w.statusBar()->currentMessage().contains("not in 1..65535"));
    QTest::qWait(200);
    QVERIFY(states.isEmpty());  // nothing was sent to the link
    QCOMPARE(p->state(), LinkState::disconnected);
    // A serial port without a baud takes the baud box's; with one, the box is not used.
    type_into(p->endpointCombo()->lineEdit(), QStringLiteral("/dev/ttyUSB0@115200"));
    QVERIFY(!p->baudCombo()->isEnabled());
    type_into(p->endpointCombo()->lineEdit(), QStringLiteral("/dev/ttyUSB0"));
    QVERIFY(p->baudCombo()->isEnabled());
    QVERIFY(p->endpointErrorLabel()->text().contains("serial port /dev/ttyUSB0"));
  }
};

QTEST_MAIN(TestTargetPanel)
#include "test_target_panel.moc"
