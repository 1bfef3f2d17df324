// The workbench's analysis (issue 13): the Spectrum dock reads a test sinusoid's amplitude (within 1 %)
// and frequency (within one bin) over the visible range, per run; display units (deg, rpm) in the plots'
// axes, the cursor table, the metrics table, the spectrum and the CSV export; the step metrics in the
// metrics table; the Help menu (shortcuts, About, eq. 8). Driven headless like test_workbench.cpp.
#include <qcustomplot.h>
#include <QAction>
#include <QDockWidget>
#include <QFile>
#include <QMenu>
#include <QMessageBox>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>
#include <numbers>

#include "model/metrics.h"
#include "ui/cursors.h"
#include "ui/main_window.h"
#include "ui/metrics_table.h"
#include "ui/plot_panels.h"
#include "ui/run_list_model.h"
#include "ui/scenario_panel.h"
#include "ui/spectrum_view.h"

using smc::model::Sample;
using smc::ui::MainWindow;
using smc::ui::SpectrumView;

namespace {

// A complete run of n samples at fs: i*_qse = offset + a cos(2 pi f t) until t_switch, then a tone at
// 3f; theta_err, omega = small sinusoids (for the units); the metrics of its scenario.
smc::ui::Run tone_run(const QString& name, double fs, int n, double a, double f, double t_switch = 1e9,
                      smc::control::ReferenceParams ref = {}) {
  smc::ui::Run r;
  r.name = name;
  r.scenario = smc::model::paper_scenario();
  r.scenario.reference = ref;
  r.samples.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    Sample& s = r.samples[static_cast<std::size_t>(k)];
    s = Sample{};
    s.t_s = k / fs;
    const double fk = s.t_s < t_switch ? f : 3 * f;
    s.i_qse_ref_A = 0.3 + a * std::cos(2 * std::numbers::pi * fk * s.t_s + 0.4);
    s.theta_err_rad = 0.01 * std::sin(2 * std::numbers::pi * 5 * s.t_s);
    s.theta_rad = 1.0 - std::exp(-s.t_s / 0.05);  // a step response for the step metrics
    s.theta_ref_rad = 1.0;
    if (smc::control::reference_kind(ref) == smc::control::ReferenceKind::step)
      s.theta_err_rad = s.theta_rad - s.theta_ref_rad;
    s.omega_rad_per_s = 10.0 + std::cos(s.t_s);
  }
  r.metrics = smc::ui::metrics_of(r.scenario, r.samples);
  r.complete = true;
  return r;
}

}  // namespace

class TestAnalysis : public QObject {
  Q_OBJECT
 private slots:
  void spectrumDockReadsATestSinusoid() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    auto* dock = w.findChild<QDockWidget*>("spectrumDock");
    QVERIFY(dock);
    dock->raise();
    SpectrumView* v = w.spectrumView();
    QCOMPARE(v->traceBox()->currentText(), QStringLiteral("i_qse_ref [A]"));  // i*_qse first
    const double fs = 5000, a = 4.2, f = 357.3;
    // Two runs overlaid: the second switches to 3f at t = 1 s, so the visible range decides its peak.
    const int id1 = w.runs()->add(tone_run("tone", fs, 10000, a, f));
    const int id2 = w.runs()->add(tone_run("switch", fs, 10000, 0.5 * a, f, 1.0));
    w.plots()->main_figure()->set_x_range(QCPRange(0.0, 0.9998));
    for (int window = 0; window < static_cast<int>(smc::model::kWindowCount); ++window) {
      v->windowBox()->setCurrentIndex(window);
      QTRY_VERIFY_WITH_TIMEOUT(!v->busy() && v->peaks().size() == 2, 10000);
      for (const auto& p : v->peaks()) {
        const double amp = p.id == id1 ? a : 0.5 * a;
        QVERIFY(p.peak.found);
        QVERIFY2(std::abs(p.peak.f_Hz - f) < p.resolution_Hz, qPrintable(QString::number(p.peak.f_Hz)));
        QVERIFY2(std::abs(p.peak.amplitude - amp) < 0.01 * amp,
                 qPrintable(QString::number(p.peak.amplitude)));
        QCOMPARE(p.samples, std::size_t{5000});  // the visible range only
      }
    }
    QCOMPARE(v->peakTable()->rowCount(), 2);
    QCOMPARE(v->plot()->graphCount(), 4);  // a spectrum and a peak marker per run
    // The second second of the run: the switched run's peak moves to 3f.
    w.plots()->main_figure()->set_x_range(QCPRange(1.0, 2.0));
    QTRY_VERIFY_WITH_TIMEOUT(!v->busy() && v->peaks().size() == 2 && v->peaks()[1].samples < 5001, 10000);
    for (const auto& p : v->peaks())
      QVERIFY(std::abs(p.peak.f_Hz - (p.id == id2 ? 3 * f : f)) < p.resolution_Hz);
    // Hiding a run removes it from the spectrum; PSD and log axes are drawn.
    w.runs()->set_visible(id2, false);
    v->scaleBox()->setCurrentIndex(1);
    v->logFrequency()->setChecked(true);
    QTRY_VERIFY_WITH_TIMEOUT(!v->busy() && v->peaks().size() == 1, 10000);
    QVERIFY(v->plot()->yAxis->label().startsWith("PSD [A^2/Hz]"));
    QCOMPARE(v->plot()->xAxis->scaleType(), QCPAxis::stLogarithmic);
  }

  void displayUnitsEverywhere() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    const int id = w.runs()->add(tone_run("tone", 1000, 2000, 1.0, 50.0));
    w.runs()->mark_complete(id);  // as a source does at the end: the metrics table lists it
    const auto* run = w.runs()->find(id);
    const double deg = 180.0 / std::numbers::pi, rpm = 60.0 / (2 * std::numbers::pi);
    QCPAxis* pos_axis = w.plots()->main_figure()->panel(0)->axis(QCPAxis::atLeft);
    QCPAxis* speed_axis = w.plots()->main_figure()->panel(1)->axis(QCPAxis::atLeft);
    QCOMPARE(pos_axis->label(), QStringLiteral("position error [rad]"));
    const double max_err_rad = run->metrics.theta_err_max_rad;
    QCOMPARE(*w.metricsTable()->value("tone", 0), max_err_rad);

    w.degreesAction()->trigger();
    w.rpmAction()->trigger();
    QVERIFY(w.displayUnits().degrees && w.displayUnits().rpm);
    // Plots: the labels name the shown unit; the ticks stay at the stored values, labelled in the shown.
    QCOMPARE(pos_axis->label(), QStringLiteral("position error [deg]"));
    QCOMPARE(speed_axis->label(), QStringLiteral("speed error [rpm]"));
    pos_axis->setRange(-0.02, 0.02);
    w.plots()->main_figure()->replot();
    const auto ticks = pos_axis->tickVector();
    const auto labels = pos_axis->tickVectorLabels();
    QVERIFY(ticks.size() >= 2);
    for (int k = 0; k < ticks.size(); ++k) {
      bool ok = false;
      const double shown = pos_axis->parentPlot()->locale().toDouble(labels[k], &ok);
      QVERIFY2(ok, qPrintable(labels[k]));
      QVERIFY2(std::abs(shown - ticks[k] * deg) < 1e-9, qPrintable(labels[k]));
    }
    // Cursor table: the trace's unit and the value converted.
    w.cursorPanel()->set_cursor(0, 0.3);
    QTableWidget* ct = w.cursorPanel()->table();
    bool found = false;
    for (int r = 0; r < ct->rowCount(); ++r)
      if (ct->item(r, 1)->text() == "theta_err [deg]") {
        found = true;
        const std::size_t k = smc::ui::sample_index_at(run->samples, 0.3);
        QCOMPARE(ct->item(r, 2)->data(Qt::UserRole).toDouble(), run->samples[k].theta_err_rad * deg);
      }
    QVERIFY(found);
    // Metrics table: header and value.
    QVERIFY(w.metricsTable()->horizontalHeaderItem(1)->text().endsWith("[deg]"));
    QVERIFY(w.metricsTable()->horizontalHeaderItem(3)->text().endsWith("[rpm]"));
    QCOMPARE(*w.metricsTable()->value("tone", 0), max_err_rad * deg);
    QVERIFY(w.metricsTable()->to_tsv().contains("[deg]"));
    // CSV export: the header names the shown units, the values are converted.
    QTemporaryDir dir;
    const QString path = dir.filePath("run.csv");
    QVERIFY(w.export_csv(id, path).isEmpty());
    QFile f(path);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QString header = QString::fromUtf8(f.readLine()).trimmed();
    QVERIFY2(
        header.startsWith("t [s],theta_ref [deg],theta [deg],omega_ref [rpm],omega [rpm],theta_err [deg]"),
        qPrintable(header));
    QVERIFY(header.contains("i_qse_ref [A]"));
    const auto cells = f.readLine().trimmed().split(',');
    QCOMPARE(cells[2].toDouble(), run->samples[0].theta_rad * deg);
    QCOMPARE(cells[4].toDouble(), run->samples[0].omega_rad_per_s * rpm);
    QCOMPARE(cells[7].toDouble(), run->samples[0].i_qse_ref_A);
    // Spectrum of theta_err: amplitude in deg.
    auto* dock = w.findChild<QDockWidget*>("spectrumDock");
    dock->raise();
    SpectrumView* v = w.spectrumView();
    v->traceBox()->setCurrentIndex(v->traceBox()->findText("theta_err [deg]"));
    QVERIFY(v->traceBox()->currentIndex() >= 0);
    v->peakFloor()->setValue(1.0);
    w.plots()->main_figure()->set_x_range(QCPRange(0, 2));
    QTRY_VERIFY_WITH_TIMEOUT(!v->busy() && v->peaks().size() == 1, 10000);
    QVERIFY2(std::abs(v->peaks()[0].peak.amplitude - 0.01 * deg) < 0.01 * 0.01 * deg,
             qPrintable(QString::number(v->peaks()[0].peak.amplitude)));
    QVERIFY(v->plot()->yAxis->label().endsWith("[deg]"));
    // Back to SI.
    w.degreesAction()->trigger();
    w.rpmAction()->trigger();
    QCOMPARE(pos_axis->label(), QStringLiteral("position error [rad]"));
    QCOMPARE(*w.metricsTable()->value("tone", 0), max_err_rad);
    QVERIFY(w.export_csv(id, path).isEmpty());
    QFile g(path);
    QVERIFY(g.open(QIODevice::ReadOnly));
    QVERIFY(QString::fromUtf8(g.readLine()).startsWith("t [s],theta_ref [rad]"));
  }

  void stepMetricsInTheMetricsTable() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    smc::control::ReferenceParams step;
    step.ref_kind = static_cast<double>(smc::control::ReferenceKind::step);
    step.step_rad = 1.0;
    w.runs()->mark_complete(w.runs()->add(tone_run("step", 1000, 2000, 1.0, 50.0, 1e9, step)));
    w.runs()->mark_complete(w.runs()->add(tone_run("cos1", 1000, 2000, 1.0, 50.0)));
    const auto* m = &w.runs()->runs()[0]->metrics;
    int rise = -1;
    for (int c = 0; c < static_cast<int>(std::size(smc::model::kMetricFields)); ++c)
      if (std::string(smc::model::kMetricFields[c].key) == "step_rise_time_s") rise = c;
    QVERIFY(rise >= 0);
    // y = 1 - e^{-t/tau}: the 10-90 % rise time is tau ln 9.
    QVERIFY(std::abs(m->step_rise_time_s - 0.05 * std::log(9.0)) < 1e-3);
    QCOMPARE(*w.metricsTable()->value("step", rise), m->step_rise_time_s);
    QVERIFY(std::isnan(*w.metricsTable()->value("cos1", rise)));  // not applicable: a dash
    QTableWidget* t = w.metricsTable();
    for (int r = 0; r < t->rowCount(); ++r)
      if (t->item(r, 0)->text() == "cos1") QCOMPARE(t->item(r, rise + 1)->text(), QStringLiteral("\u2013"));
    t->sortItems(rise + 1);  // NaN sorts after the numbers
    QCOMPARE(t->item(0, 0)->text(), QStringLiteral("step"));
  }

  void helpMenu() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    QMenu* help = w.helpMenu();
    QVERIFY(help);
    // Shortcuts: generated from the actions, so every shortcut the window has is listed.
    const QStringList rows = w.shortcut_list();
    QVERIFY(rows.contains("F5\tRun"));
    QVERIFY(rows.contains("Ctrl+F5\tRun all controllers"));
    for (const QAction* a : w.findChildren<QAction*>())
      for (const auto& k : a->shortcuts()) {
        const QString keys = k.toString(QKeySequence::NativeText);
        QVERIFY2(std::any_of(rows.begin(), rows.end(), [&](const QString& r) { return r.contains(keys); }),
                 qPrintable(keys));
      }
    w.findChild<QAction*>("helpShortcuts")->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(
        w.findChild<QDialog*>("shortcutsDialog") && w.findChild<QDialog*>("shortcutsDialog")->isVisible(),
        5000);
    QVERIFY(w.findChild<QDialog*>("shortcutsDialog")->findChild<QTableWidget*>()->rowCount() == rows.size());
    // About: versions and build.
    const QString about = w.about_text();
    QVERIFY(about.contains(SMC_VERSION));
    QVERIFY(about.contains(QString::fromLatin1(qVersion())));
    QVERIFY(about.contains("gcc") || about.contains("clang"));
    w.findChild<QAction*>("helpAbout")->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(
        w.findChild<QMessageBox*>("aboutBox") && w.findChild<QMessageBox*>("aboutBox")->isVisible(), 5000);
    // Eq. 8: "What's this?" on the verdict and a Help entry, explaining "fails" and lambda_min = inf.
    const QString wt = w.scenarioPanel()->gainConditionLabel()->whatsThis();
    QVERIFY(wt.contains("sufficient") && wt.contains("not</i> a fault") && wt.contains("&infin;"));
    w.findChild<QAction*>("helpEq8")->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(
        w.findChild<QMessageBox*>("eq8Box") && w.findChild<QMessageBox*>("eq8Box")->isVisible(), 5000);
    QCOMPARE(w.findChild<QMessageBox*>("eq8Box")->text(), MainWindow::eq8_explanation());
  }
};

QTEST_MAIN(TestAnalysis)
#include "test_analysis.moc"
