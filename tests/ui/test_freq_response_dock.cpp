// The Frequency response dock (issue 13), driven headless: View > Frequency response opens it; with no
// excited run it says so; Run simulates the editor's scenario with the dock's excitation as a new run,
// whose gain and phase are drawn and whose bandwidth and margins in the table equal model::
// analyse_samples' on that run's samples (the same computation as `smc-sim freqresp`); the loop and
// the T/L choice recompute; a run without an excitation is not analysed.
#include <qcustomplot.h>
#include <QAction>
#include <QComboBox>
#include <QDockWidget>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QPushButton>
#include <QTableWidget>
#include <QTest>
#include <cmath>

#include "model/freq_response.h"
#include "ui/freq_response_view.h"
#include "ui/main_window.h"
#include "ui/run_list_model.h"

using smc::ui::FreqResponseView;
using smc::ui::MainWindow;

namespace {

QAction* view_action(MainWindow& w, const QString& text) {
  for (QAction* m : w.menuBar()->actions())
    if (m->menu() && m->text() == QObject::tr("&View"))
      for (QAction* a : m->menu()->actions())
        if (a->text() == text) return a;
  return nullptr;
}

// Graphs that hold at least one drawn (finite) point.
bool has_points(const QCustomPlot* p) {
  if (p->graphCount() == 0) return false;
  for (int g = 0; g < p->graphCount(); ++g) {
    int finite = 0;
    for (auto it = p->graph(g)->data()->constBegin(); it != p->graph(g)->data()->constEnd(); ++it)
      finite += std::isfinite(it->value) ? 1 : 0;
    if (finite < 10) return false;
  }
  return true;
}

}  // namespace

class TestFreqResponseDock : public QObject {
  Q_OBJECT
 private slots:
  void runThenReadTheBode() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    auto* dock = w.findChild<QDockWidget*>("freqResponseDock");
    QVERIFY(dock);
    QAction* open = view_action(w, QObject::tr("Frequency response"));
    QVERIFY(open);
    if (dock->isHidden() || !open->isChecked()) open->trigger();
    dock->raise();
    FreqResponseView* v = w.freqResponseView();
    QVERIFY(v);
    QTRY_VERIFY_WITH_TIMEOUT(v->isVisible(), 10000);
    auto* note = v->findChild<QLabel*>("freqNote");
    QVERIFY(note);
    v->schedule();
    QTRY_VERIFY_WITH_TIMEOUT(!v->busy() && note->text().contains("No run with an excitation"), 10000);

    // A normal run (no excitation) is not analysed.
    w.runAction()->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(w.runs()->runs().size() == 1 && w.runs()->runs().back()->complete, 60000);
    QTRY_VERIFY_WITH_TIMEOUT(!v->busy(), 10000);
    QVERIFY(v->results().empty());

    QCOMPARE(v->loopBox()->currentText(), QStringLiteral("current"));
    v->runButton()->click();
    QTRY_VERIFY_WITH_TIMEOUT(w.runs()->runs().size() == 2 && w.runs()->runs().back()->complete, 60000);
    const smc::ui::Run& run = *w.runs()->runs().back();
    QVERIFY2(run.name.startsWith("FR current chirp"), qPrintable(run.name));
    QCOMPARE(smc::control::excite_signal(run.scenario.excite), smc::control::ExciteSignal::chirp);
    QTRY_VERIFY_WITH_TIMEOUT(!v->busy() && v->results().size() == 1, 20000);

    const auto want =
        smc::model::analyse_samples(smc::control::ExciteLoop::current, run.samples, run.scenario.excite,
                                    smc::model::position_period_s(run.scenario), {});
    QVERIFY2(want.error.empty(), want.error.c_str());
    QVERIFY(want.bandwidth.found);
    const auto& got = v->results()[0];
    QCOMPARE(got.id, run.id);
    QCOMPARE(got.response.bandwidth.f_Hz, want.bandwidth.f_Hz);
    QCOMPARE(got.response.phase_margin.found, want.phase_margin.found);
    QCOMPARE(got.response.phase_margin.value, want.phase_margin.value);
    QCOMPARE(got.response.gain_margin.value, want.gain_margin.value);
    QTableWidget* t = v->table();
    QCOMPARE(t->rowCount(), 1);
    QCOMPARE(t->item(0, 0)->text(), run.name);
    QCOMPARE(t->item(0, 1)->text(), QStringLiteral("%1 Hz").arg(want.bandwidth.f_Hz, 0, 'g', 4));
    QVERIFY2(t->item(0, 3)->text().contains(QString::number(want.phase_margin.value, 'g', 3)),
             qPrintable(t->item(0, 3)->text()));
    QVERIFY(has_points(v->gainPlot()));
    QVERIFY(has_points(v->phasePlot()));
    QCOMPARE(v->gainPlot()->graphCount(), 1);  // the run without an excitation is not drawn
    QCOMPARE(v->gainPlot()->graph(0)->dataCount(), static_cast<int>(want.f_Hz.size()));

    // The loop gain L instead of T: the same read-outs, other curves.
    int mid = 0;  // a coherent point near the bandwidth: |T| is about -3 dB there, |L| about 0 dB
    while (
        static_cast<std::size_t>(mid) < want.f_Hz.size() &&
        !(want.coherent[static_cast<std::size_t>(mid)] && want.f_Hz[static_cast<std::size_t>(mid)] >= 100.0))
      ++mid;
    QVERIFY(static_cast<std::size_t>(mid) < want.f_Hz.size());
    const double T_mid_dB = v->gainPlot()->graph(0)->data()->at(mid)->value;
    QVERIFY(std::isfinite(T_mid_dB));
    v->showBox()->setCurrentIndex(1);
    QTRY_VERIFY_WITH_TIMEOUT(!v->busy() && v->results().size() == 1, 20000);
    QVERIFY(has_points(v->gainPlot()));
    const double L_mid_dB = v->gainPlot()->graph(0)->data()->at(mid)->value;
    QVERIFY(std::isfinite(L_mid_dB) && L_mid_dB != T_mid_dB);
    QCOMPARE(v->results()[0].response.bandwidth.f_Hz, want.bandwidth.f_Hz);

    // The speed loop on the same run: analyse_samples' speed-loop answer.
    v->loopBox()->setCurrentIndex(1);
    QTRY_VERIFY_WITH_TIMEOUT(!v->busy() && v->results().size() == 1 &&
                                 v->results()[0].response.loop == smc::control::ExciteLoop::speed,
                             20000);
    const auto speed =
        smc::model::analyse_samples(smc::control::ExciteLoop::speed, run.samples, run.scenario.excite,
                                    smc::model::position_period_s(run.scenario), {});
    QCOMPARE(v->results()[0].response.bandwidth.found, speed.bandwidth.found);
    if (speed.bandwidth.found) QCOMPARE(v->results()[0].response.bandwidth.f_Hz, speed.bandwidth.f_Hz);
  }
};

QTEST_MAIN(TestFreqResponseDock)
#include "test_freq_response_dock.moc"
