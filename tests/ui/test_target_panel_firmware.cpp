// The workbench against the emulated MCU, as the user would do it: boot the firmware with
// scripts/qemu-target, connect the Target panel, upload gains with read-back, start a run, and watch
// the MCU's position error, speed error, control current and sliding variable arrive live in the
// plots next to the same scenario simulated on the desktop. The firmware runs control::Drive and the
// on-target plant in single precision (--duration-ms 400); the simulated run is double precision.
#include <QDockWidget>
#include <QLineEdit>
#include <QPushButton>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTest>
#include <cmath>

#include "../hardware/qemu_target.h"
#include "ui/main_window.h"
#include "ui/plot_panels.h"
#include "ui/run_list_model.h"
#include "ui/scenario_panel.h"
#include "ui/target_panel.h"
#include "ui/target_stats_view.h"

using smc::hardware::LinkState;
using smc::hardware::UploadResult;
using smc::ui::MainWindow;
using smc::ui::TargetPanel;

namespace {

void type_into(MainWindow& w, const char* key, const QString& text) {
  QLineEdit* e = w.scenarioPanel()->findChild<QLineEdit*>(QString::fromLatin1(key));
  QVERIFY2(e, key);
  e->selectAll();
  QTest::keyClick(e, Qt::Key_Backspace);
  QTest::keyClicks(e, text);
}

}  // namespace

class TestTargetPanelFirmware : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

  void workbenchRunsTheEmulatedMcu() {
    smc_target_test::QemuTarget qemu;
    const QString where = qemu.start({"--duration-ms", "400"});
    QVERIFY2(!where.isEmpty(), qPrintable(qemu.err));
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    TargetPanel* p = w.targetPanel();
    w.targetAction()->setChecked(true);
    w.findChild<QDockWidget*>("targetDock")->raise();
    p->linkTimeoutSpin()->setValue(2000);  // QEMU's round trip under a loaded test machine
    p->endpointCombo()->lineEdit()->setText(where);
    QTest::mouseClick(p->connectButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(p->state() == LinkState::ready, 30000);
    QTRY_VERIFY_WITH_TIMEOUT(p->identityLabel()->text().contains("smc-firmware"), 5000);

    // Gains from the editor, written and read back (the MCU holds them rounded to float).
    type_into(w, "hosm_W", "6.5");
    type_into(w, "duration_s", "0.4");
    QVERIFY(w.scenarioPanel()->valid());
    QSignalSpy uploaded(p, &TargetPanel::uploadFinished);
    QTest::mouseClick(p->applyButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(!uploaded.isEmpty(), 20000);
    const UploadResult r = uploaded.takeFirst().at(0).value<UploadResult>();
    QVERIFY2(r.ok, qPrintable(r.message));

    // The run on the MCU, live into the plots: every 4th position tick (QEMU's UART carries ~0.15 MB/s).
    p->decimationSpin()->setValue(4);
    QSignalSpy started(p, &TargetPanel::hardwareRunStarted);
    QSignalSpy finished(p, &TargetPanel::hardwareRunFinished);
    int batches = 0;
    connect(p, &TargetPanel::hardwareSamples, this,
            [&batches](int, const std::vector<smc::model::Sample>&) { ++batches; });
    QTest::mouseClick(p->startButton(), Qt::LeftButton);
    QTRY_VERIFY_WITH_TIMEOUT(!started.isEmpty(), 10000);
    const int id = started.at(0).at(0).toInt();
    QTRY_VERIFY_WITH_TIMEOUT(!finished.isEmpty(), 30000);
    const smc::ui::Run* hw = w.runs()->find(id);
    QVERIFY(hw && hw->hardware && hw->complete);
    QVERIFY2(hw->end_reason.isEmpty(), qPrintable(hw->end_reason));
    QVERIFY2(batches >= 2, qPrintable(QString::number(batches)));  // it arrived while running
    QCOMPARE(hw->samples.size(), std::size_t{500});
    QCOMPARE(p->counterLabel("lost_frames")->text(), QStringLiteral("0"));
    QCOMPARE(w.plots()->main_figure()->graphs(id, 0).front()->dataCount(), 500);

    // The same scenario simulated on the desktop, next to it: max |theta_err| within 2 %.
    QSignalSpy sim_done(&w, &MainWindow::runFinished);
    w.runAction()->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(!sim_done.isEmpty(), 60000);
    const smc::ui::Run* sim = w.runs()->find(sim_done.at(0).at(0).toInt());
    QVERIFY(sim && sim->complete && !sim->hardware);
    qInfo("max |theta_err|: MCU %.7f rad, desktop %.7f rad", hw->metrics.theta_err_max_rad,
          sim->metrics.theta_err_max_rad);
    QVERIFY(std::abs(hw->metrics.theta_err_max_rad - sim->metrics.theta_err_max_rad) <=
            0.02 * sim->metrics.theta_err_max_rad);

    // The MCU's execution profile in the Execution group: cycles of its 25 MHz clock, its stack.
    const smc::ui::TargetStatsView* ex = p->statsView();
    QTRY_VERIFY_WITH_TIMEOUT(ex->valueLabel("stack")->text() != QStringLiteral("not reported"), 5000);
    QVERIFY2(ex->valueLabel("cost")->text().contains("cycles"), qPrintable(ex->valueLabel("cost")->text()));

    if (const QString shot = qEnvironmentVariable("SMC_FIRMWARE_PANEL_SCREENSHOT"); !shot.isEmpty())
      QVERIFY(w.screenshot().save(shot));
    QTest::mouseClick(p->disconnectButton(), Qt::LeftButton);
    QTRY_COMPARE_WITH_TIMEOUT(p->state(), LinkState::disconnected, 5000);
  }
};

QTEST_MAIN(TestTargetPanelFirmware)
#include "test_target_panel_firmware.moc"
