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
#include <QFileInfo>
#include <QTemporaryDir>
#include <cmath>

#include "ui/main_window.h"
#include "ui/plot_panels.h"
#include "ui/run_list_model.h"
#include "ui/small_multiples.h"
#include "ui/stacked_plot.h"

using smc::ui::MainWindow;

namespace {

void type_and_return(MainWindow& w, const char* key, const QString& text) {
  QLineEdit* e = w.findChild<QLineEdit*>(QString::fromLatin1(key));
  QVERIFY2(e, key);
  e->selectAll();
  QTest::keyClick(e, Qt::Key_Backspace);
  QTest::keyClicks(e, text);
  QTest::keyClick(e, Qt::Key_Return);
}

bool settled(MainWindow& w) {
  const auto& rs = w.runs()->runs();
  return !w.running() && (rs.empty() || rs.back()->complete);
}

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
    QCOMPARE(replots.count(), 1);  // one frame per edit: no resize, no frame without the live run
    QCOMPARE(fig->full_replots(), full);
    QCOMPARE(fig->live_replots(), live + 1);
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
};

QTEST_MAIN(TestWorkbenchViews)
#include "test_workbench_views.moc"
