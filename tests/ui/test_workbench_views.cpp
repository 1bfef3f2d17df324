// The workbench as engineers use it (issue 13), the views: live tuning with eight runs shown
// redraws only the live run (defect 12); a chattering run does not swamp the others (defect 3);
// the window and its docks fit a 1366x768 screen (defect 10). Driven headless like
// tests/ui/test_workbench.cpp.
#include <QAction>
#include <QApplication>
#include <QLineEdit>
#include <QSignalSpy>
#include <QTest>

#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QScrollBar>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTableWidget>
#include <QTemporaryDir>
#include <cmath>

#include "hardware/target_link.h"
#include "ui/cursors.h"
#include "ui/main_window.h"
#include "ui/metrics_table.h"
#include "ui/plot_panels.h"
#include "ui/run_feed.h"
#include "ui/run_list_model.h"
#include "ui/scenario_panel.h"
#include "ui/small_multiples.h"
#include "ui/stacked_plot.h"
#include "ui/target_panel.h"
#include "ui/target_run_source.h"

#include "tests/support/workbench_input.h"

using smc::test::settled;
using smc::test::type_and_return;
using smc::ui::MainWindow;

namespace {

// Lets the queued replots (posted events, zero-time timers) run.
void flush_events() {
  for (int k = 0; k < 10; ++k) QCoreApplication::processEvents();
}

}  // namespace

class TestWorkbenchViews : public QObject {
  Q_OBJECT
 private slots:
  // Defect 12: an edit with 8 runs shown cost three replots of every graph (the stale banner
  // resized the plots on the first keystroke and again when it went), 64 ms on a busy machine.
  void liveEditRedrawsOnlyTheLiveRun() {
    MainWindow w(false);
    w.set_quiet(true);
    w.resize(1400, 900);
    w.show();
    QSignalSpy idle(&w, &MainWindow::idle);
    for (int k = 0; k < 2; ++k) {  // the paper's four controllers twice: 8 runs
      idle.clear();
      QVERIFY(w.run_all_controllers());
      QTRY_VERIFY_WITH_TIMEOUT(!idle.isEmpty(), 60000);
    }
    w.autoRerunAction()->setChecked(true);
    type_and_return(w, "hosm_W", "9");  // the first live run
    QTRY_VERIFY_WITH_TIMEOUT(settled(w) && w.runs()->runs().size() == 9, 20000);
    flush_events();
    auto* fig = w.plots()->main_figure();
    fig->replot();  // everything drawn: the next replot shows what the edit changed
    QSignalSpy replots(fig, &QCustomPlot::afterReplot);
    const int full = fig->full_replots(), live = fig->live_replots();
    type_and_return(w, "hosm_W", "9.5");  // replaces the live run
    QTRY_VERIFY_WITH_TIMEOUT(settled(w) && w.runs()->runs().back()->scenario.gains.hosm_W == 9.5, 20000);
    QTRY_VERIFY_WITH_TIMEOUT(!replots.isEmpty(), 5000);
    flush_events();
    // No full replot (no resize, no frame of every graph): each frame redrew only the live run. A fast
    // run ends within one frame; a slow build (the sanitizers) may show it part-way first.
    QCOMPARE(fig->full_replots(), full);
    QVERIFY(fig->live_replots() > live);
    QCOMPARE(fig->live_replots() - live, static_cast<int>(replots.count()));
    // The picture composed from the kept buffers is the one a full replot draws.
    const QImage partial = fig->grab().toImage();
    fig->replot();
    QCOMPARE(fig->grab().toImage(), partial);

    // Anything else that changes (here: a run hidden, which rescales) takes a full replot.
    w.runs()->set_visible(w.runs()->runs().front()->id, false);
    QTRY_COMPARE_WITH_TIMEOUT(fig->full_replots(), full + 2, 5000);
  }

  // Defect 3: after "Run all controllers" sgn's +-9 A band swamped the shared current axis, in
  // exported plots too. Side by side, each run has a panel on its own scale.
  void sideBySideGivesEachRunItsOwnScale() {
    MainWindow w(false);
    w.set_quiet(true);
    w.resize(1366, 768);
    w.show();
    type_and_return(w, "duration_s", "0.5");
    QSignalSpy idle(&w, &MainWindow::idle);
    QVERIFY(w.run_all_controllers());
    QTRY_VERIFY_WITH_TIMEOUT(!idle.isEmpty(), 60000);
    auto* side = w.plots()->side_by_side();
    QVERIFY(side);
    w.plots()->setCurrentWidget(side);
    QCOMPARE(w.plots()->current_plot(), side);
    QCOMPARE(side->traceCombo()->currentText(), QString("i*_qse [A]"));
    QCOMPARE(side->panel_count(), 4);
    int sgn = -1;
    for (int k = 0; k < side->panel_count(); ++k) {
      const smc::ui::Run* r = w.runs()->find(side->panel_run(k));
      QVERIFY(r);
      double hi = 0;
      for (const auto& x : r->samples) hi = std::max(hi, std::abs(x.i_qse_ref_A));
      const QCPRange y = side->panel(k)->axis(QCPAxis::atLeft)->range();
      // Its own range: the run's extremes within a 5 % margin (the others' +-9 A not among them).
      QVERIFY2(
          y.upper <= hi * 1.11 + 1e-9 && y.lower >= -hi * 1.11 - 1e-9 && y.size() <= 2.2 * hi + 1e-9,
          qPrintable(QString("%1: %2 .. %3, |i*| <= %4").arg(r->name).arg(y.lower).arg(y.upper).arg(hi)));
      if (r->scenario.controller == smc::control::ControllerKind::sgn) sgn = r->id;
    }
    QVERIFY(sgn > 0);
    // The time axis is the figures' one; hiding a run removes its panel; the signal is a choice.
    QCOMPARE(side->panel(0)->axis(QCPAxis::atBottom)->range(), w.plots()->main_figure()->x_range());
    w.runs()->set_visible(sgn, false);
    QTRY_COMPARE_WITH_TIMEOUT(side->panel_count(), 3, 5000);
    side->traceCombo()->setCurrentIndex(0);
    QCOMPARE(side->panel(0)->axis(QCPAxis::atLeft)->label(), QString("theta_err [rad]"));

    // The main figure, not on screen when sgn was hidden, is exported rescaled.
    QTemporaryDir dir;
    QCOMPARE(w.export_all(dir.path()), QString());
    QVERIFY(QFileInfo::exists(dir.filePath("plots.png")));
    const QCPRange current = w.plots()->main_figure()->panel(2)->axis(QCPAxis::atLeft)->range();
    QVERIFY2(current.upper < 8.0 && current.lower > -8.0,
             qPrintable(QString("%1 .. %2").arg(current.lower).arg(current.upper)));
  }

  // Defect 10: the 1400x900 window overflowed a 1366x768 screen, plots were ~75 px tall, the
  // cursor table and the metrics table needed scrolling, the hardware run was below the fold.
  void fitsA1366x768Screen() {
    MainWindow w(false);
    w.set_quiet(true);
    QVERIFY2(w.width() <= 1366 && w.height() <= 768 - 40,  // a desktop panel and the title bar
             qPrintable(QString("%1x%2").arg(w.width()).arg(w.height())));
    w.show();
    type_and_return(w, "duration_s", "0.5");
    QSignalSpy idle(&w, &MainWindow::idle);
    QVERIFY(w.run_all_controllers());
    QTRY_VERIFY_WITH_TIMEOUT(!idle.isEmpty(), 60000);
    flush_events();
    for (auto* d : w.findChildren<QDockWidget*>())
      if (d->isVisible() && !d->visibleRegion().isEmpty())  // a tab behind another has no region
        QVERIFY2(w.rect().contains(d->geometry()), qPrintable(QString("%1 at %2,%3 %4x%5")
                                                                  .arg(d->objectName())
                                                                  .arg(d->x())
                                                                  .arg(d->y())
                                                                  .arg(d->width())
                                                                  .arg(d->height())));
    auto* fig = w.plots()->main_figure();
    fig->replot();  // its layout as drawn now
    for (int k = 0; k < fig->panel_count(); ++k)
      QVERIFY2(fig->panel(k)->rect().height() >= 80,  // ~75 px before, at 1400x900
               qPrintable(QString("panel %1: %2 px of %3")
                              .arg(k)
                              .arg(fig->panel(k)->rect().height())
                              .arg(fig->height())));

    // Cursors: A, B, B - A of every trace without scrolling sideways; delta t and 1/delta t.
    w.findChild<QDockWidget*>("cursorsDock")->raise();
    flush_events();
    QTableWidget* cursors = w.cursorPanel()->table();
    QStringList widths;
    for (int c = 0; c < cursors->columnCount(); ++c) widths << QString::number(cursors->columnWidth(c));
    QVERIFY2(cursors->horizontalScrollBar()->maximum() == 0,
             qPrintable(widths.join(" + ") + " in " + QString::number(cursors->viewport()->width())));
    QVERIFY(w.cursorPanel()->deltaLabel()->isVisible());
    QVERIFY(w.cursorPanel()->deltaLabel()->text().contains("Hz"));

    // Metrics: the run and the first five metrics (theta and omega errors, i*) without scrolling.
    auto* m = w.metricsTable();
    QCOMPARE(m->rowCount(), 4);
    QVERIFY2(m->columnViewportPosition(5) + m->columnWidth(5) <= m->viewport()->width(),
             qPrintable(QString("%1 + %2 > %3")
                            .arg(m->columnViewportPosition(5))
                            .arg(m->columnWidth(5))
                            .arg(m->viewport()->width())));

    // Target: the hardware run's Start button on screen without scrolling the dock.
    w.findChild<QDockWidget*>("targetDock")->raise();
    flush_events();
    auto* scroll = qobject_cast<QScrollArea*>(w.findChild<QDockWidget*>("targetDock")->widget());
    QVERIFY(scroll);
    QPushButton* start = w.targetPanel()->startButton();
    const int bottom = start->mapTo(scroll->viewport(), QPoint(0, start->height())).y();
    QVERIFY2(bottom <= scroll->viewport()->height(),
             qPrintable(QString("%1 > %2").arg(bottom).arg(scroll->viewport()->height())));
  }

  // Defect 10: the metrics table had no difference from the baseline.
  void metricsShowTheDifferenceFromTheBaseline() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    type_and_return(w, "duration_s", "0.1");
    QSignalSpy done(&w, &MainWindow::runFinished);
    w.runAction()->trigger();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 20000);
    type_and_return(w, "hosm_W", "12");
    w.runAction()->trigger();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 2, 20000);
    const auto& rs = w.runs()->runs();
    w.runs()->set_baseline(rs.front()->id, true);
    auto* m = w.metricsTable();
    m->differenceAction()->trigger();
    QVERIFY(m->difference_mode());
    const double v = rs.back()->metrics.theta_err_max_rad, b = rs.front()->metrics.theta_err_max_rad;
    QVERIFY(v != b);
    for (int row = 0; row < m->rowCount(); ++row) {
      const QString text = m->item(row, 1)->text();
      if (m->item(row, 0)->text() == rs.back()->name)
        QVERIFY2(text.startsWith((v > b ? "+" : "") + QString::number(v - b, 'g', 3)) && text.contains('%'),
                 qPrintable(text));
      else
        QCOMPARE(text, QString::number(b, 'g', 4));  // the baseline keeps its values
    }
    QCOMPARE(*m->value(rs.back()->name, 0), v);  // values stay the data (copy, sort)
    m->set_difference_mode(false);
    for (int row = 0; row < m->rowCount(); ++row) QVERIFY(!m->item(row, 1)->text().contains('%'));
  }

  // Defect 7: the recordings lived in ~/.local/share/smc-workbench/smc-workbench/recordings and
  // their path was cut off; the Target panel had no key file; a failed hardware run left no trace;
  // the status bar showed simulation figures during a hardware run.
  void targetPanelRecordingsKeyAndStatus() {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName("smc-workbench");
    QCoreApplication::setApplicationName("smc-workbench");
    const QString dir = smc::ui::TargetPanel::recordings_dir();
    QVERIFY2(dir.endsWith("/smc-workbench/recordings") && !dir.contains("smc-workbench/smc-workbench"),
             qPrintable(dir));
    const QString legacy = smc::ui::TargetPanel::legacy_recordings_dir();
    QVERIFY2(legacy.contains("smc-workbench/smc-workbench"), qPrintable(legacy));
    QDir(dir).removeRecursively();
    QDir(legacy).removeRecursively();
    QVERIFY(QDir().mkpath(legacy));
    QFile old(QDir(legacy).filePath("20240101-000000-000.csv"));
    QVERIFY(old.open(QIODevice::WriteOnly));
    old.close();
    QCOMPARE(smc::ui::TargetPanel::open_recording_dir(), legacy);  // old recordings still found
    QDir(legacy).removeRecursively();
    QCOMPARE(smc::ui::TargetPanel::open_recording_dir(), dir);

    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    auto* p = w.targetPanel();
    QCOMPARE(p->linkTimeoutSpin()->value(), smc::hardware::LinkOptions{}.silence_timeout_ms);
    QVERIFY(p->keyFileEdit());
    QVERIFY(p->keyFileEdit()->text().isEmpty());

    // The recording path: whole when it fits, else elided in the middle; whole in the tooltip.
    const QString path = dir + "/20250101-120000-123.csv";
    auto* label = p->recordingLabel();
    label->set_full_text(path);
    label->resize(2000, label->height());
    QCOMPARE(label->text(), path);
    label->resize(120, label->height());
    QVERIFY2(label->text() != path && label->text().endsWith(".csv") && label->text().contains(QChar(0x2026)),
             qPrintable(label->text()));
    QCOMPARE(label->toolTip(), path);

    // A run that could not start stays in the run list with the reason.
    p->runSource()->expect(w.scenarioPanel()->scenario(), 1);
    p->runSource()->fail_start("Target disconnected: no data from the target for 66 ms");
    QCOMPARE(w.runs()->runs().size(), std::size_t{1});
    const smc::ui::Run& failed = *w.runs()->runs().back();
    QVERIFY(failed.hardware);
    const QString state =
        w.runs()->data(w.runs()->index(0, smc::ui::RunListModel::kState), Qt::DisplayRole).toString();
    QVERIFY2(state.contains("failed to start") && state.contains("66 ms"), qPrintable(state));

    // During a hardware run the status bar shows it (its samples as the source delivers them).
    auto status_texts = [&] {
      QStringList t;
      for (auto* l : w.statusBar()->findChildren<QLabel*>()) t << l->text();
      return t.join(" | ");
    };
    smc::ui::RunStart start;
    start.run.scenario = w.scenarioPanel()->scenario();
    start.run.hardware = true;
    emit p->runSource()->runBegun(start);
    std::vector<smc::model::Sample> batch(250);
    for (std::size_t k = 0; k < batch.size(); ++k) batch[k].t_s = static_cast<double>(k) / 5000.0;
    emit p->runSource()->samplesArrived(batch);
    w.update();
    QTRY_VERIFY_WITH_TIMEOUT(
        status_texts().contains("hardware run") && status_texts().contains("250 samples"), 5000);
    QVERIFY2(!status_texts().contains("simulated"), qPrintable(status_texts()));
    emit p->runSource()->runEnded(smc::ui::RunEnd{});
    QTRY_VERIFY_WITH_TIMEOUT(!status_texts().contains("hardware run"), 5000);
  }
};

QTEST_MAIN(TestWorkbenchViews)
#include "test_workbench_views.moc"
