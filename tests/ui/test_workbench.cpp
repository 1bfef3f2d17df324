// The workbench main window driven as a user would, headless: gains typed into the generated
// editor, Run / Stop through their actions, exports, sessions and cursors checked against the
// numbers of the model itself (model::run_scenario, the samples).
#include <matio.h>
#include <QAction>
#include <QComboBox>
#include <QDir>
#include <QFile>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QSignalSpy>
#include <QSlider>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <cmath>
#include <cstdlib>

#include "model/runner.h"
#include "model/scenario_io.h"
#include "model/sinks.h"
#include "ui/cursors.h"
#include "ui/main_window.h"
#include "ui/metrics_table.h"
#include "ui/param_form.h"
#include "ui/plot_panels.h"
#include "ui/presets.h"
#include "ui/scenario_panel.h"

using smc::ui::MainWindow;

namespace {

void type_into(MainWindow& w, const char* key, const QString& text) {
  QLineEdit* e = w.findChild<QLineEdit*>(QString::fromLatin1(key));
  QVERIFY2(e, key);
  e->selectAll();
  QTest::keyClick(e, Qt::Key_Backspace);
  QTest::keyClicks(e, text);
  QTest::keyClick(e, Qt::Key_Return);  // a complete entry: committed (auto re-run listens to that)
}

// Runs the panel's scenario and waits for the run to finish; returns its id.
int run_and_wait(MainWindow& w) {
  QSignalSpy done(&w, &MainWindow::runFinished);
  w.runAction()->trigger();
  if (!done.wait(60000)) return -1;
  return done.takeFirst().at(0).toInt();
}

const smc::ui::Run& last_run(MainWindow& w) {
  return *w.runs()->runs().back();
}

bool write_text(const QString& path, const QByteArray& text) {
  QFile f(path);
  return f.open(QIODevice::WriteOnly) && f.write(text) == text.size();
}

}  // namespace

class TestWorkbench : public QObject {
  Q_OBJECT
 private slots:
  void runFromEditorFillsPlotsAndMetrics() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    type_into(w, "hosm_W", "10");
    QCOMPARE(w.scenarioPanel()->scenario().gains.hosm_W, 10.0);
    QVERIFY(w.runAction()->isEnabled());
    const int id = run_and_wait(w);
    QVERIFY(id > 0);
    const auto& run = *w.runs()->find(id);
    QVERIFY(run.complete);

    // The same scenario through the command line's path: same samples, same metrics.
    smc::model::RecorderSink rec;
    const auto report = smc::model::run_scenario(run.scenario, &rec);
    QCOMPARE(run.samples.size(), rec.samples.size());
    QVERIFY(run.samples.size() > 1000);
    QCOMPARE(run.samples.back().t_s, rec.samples.back().t_s);

    for (auto* fig : w.plots()->time_figures())
      for (int k = 0; k < fig->panel_count(); ++k) {
        const auto graphs = fig->graphs(id, k);
        QCOMPARE(graphs.size(), fig->panel_defs()[static_cast<std::size_t>(k)].traces.size());
        for (std::size_t j = 0; j < graphs.size(); ++j) {
          QCOMPARE(graphs[j]->dataCount(), static_cast<int>(run.samples.size()));
          const auto field = fig->panel_defs()[static_cast<std::size_t>(k)].traces[j].field;
          const std::size_t mid = run.samples.size() / 2;
          QCOMPARE(graphs[j]->data()->at(static_cast<int>(mid))->value, rec.samples[mid].*field);
        }
      }
    QCOMPARE(w.plots()->phase_points(id), static_cast<int>(run.samples.size()) - 1);

    for (int f = 0; f < static_cast<int>(std::size(smc::model::kMetricFields)); ++f) {
      const auto v = w.metricsTable()->value(run.name, f);
      QVERIFY(v.has_value());
      QCOMPARE(*v, report.metrics.*(smc::model::kMetricFields[f].field));
    }
  }

  void invalidGainDisablesRun() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    QVERIFY(w.runAction()->isEnabled());
    type_into(w, "hosm_W", "-1");
    QVERIFY(!w.runAction()->isEnabled());
    const QString msg = w.scenarioPanel()->messageLabel()->text();
    QVERIFY2(msg.contains("hosm_W") && msg.contains("(0, 10000] 1/s"), qPrintable(msg));
    QVERIFY(!w.start_run());
    type_into(w, "hosm_W", "abc");
    QVERIFY(!w.runAction()->isEnabled());
    QVERIFY(w.scenarioPanel()->messageLabel()->text().contains("not a number"));
    type_into(w, "hosm_W", "8");
    QVERIFY(w.runAction()->isEnabled());
    QVERIFY(w.scenarioPanel()->messageLabel()->text().isEmpty());
  }

  void stopInterruptsLongRunQuickly() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    type_into(w, "duration_s", "60");
    w.set_pacing(smc::ui::Pacing::real_time);
    QSignalSpy done(&w, &MainWindow::runFinished);
    w.runAction()->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(!w.runs()->runs().empty() && last_run(w).samples.size() > 100, 10000);
    QCOMPARE(done.count(), 0);  // a 60 s real-time run: nothing came before the stop
    const double t_at_stop_s = last_run(w).samples.back().t_s;
    w.stopAction()->trigger();
    // How quickly in simulated time, which real-time pacing ties to the wall clock but a loaded machine
    // (sanitizers) only slows: the run ends within 2 s of where the window had it, far short of 60 s.
    // The wall-clock bound is only against a hang.
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 1, 10000);
    QCOMPARE(last_run(w).end, smc::model::RunOutcome::End::stopped);
    const double t_end_s = last_run(w).samples.back().t_s;
    QVERIFY2(t_end_s >= t_at_stop_s && t_end_s < t_at_stop_s + 2.0,
             qPrintable(QString("stopped at %1 s, ended at %2 s").arg(t_at_stop_s).arg(t_end_s)));
  }

  void exportsParseBack() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    type_into(w, "duration_s", "0.4");
    const int id = run_and_wait(w);
    QVERIFY(id > 0);
    const auto& run = *w.runs()->find(id);
    QTemporaryDir dir;
    const QString csv = dir.filePath("run.csv"), mat = dir.filePath("run.mat");
    QCOMPARE(w.export_csv(id, csv), QString());
    QCOMPARE(w.export_mat(id, mat), QString());
    check_csv(csv, run.samples, -1e300, 1e300);
    check_mat(mat, run.samples, -1e300, 1e300);

    // Visible range only.
    w.visibleRangeAction()->setChecked(true);
    w.plots()->set_frozen(true);
    w.plots()->main_figure()->set_x_range(QCPRange(0.1, 0.2));
    QCOMPARE(w.export_csv(id, csv), QString());
    QCOMPARE(w.export_mat(id, mat), QString());
    check_csv(csv, run.samples, 0.1, 0.2);
    check_mat(mat, run.samples, 0.1, 0.2);

    for (const char* ext : {"png", "pdf", "svg"}) {
      const QString p = dir.filePath(QString("plot.%1").arg(ext));
      QCOMPARE(w.export_plot(p), QString());
      QVERIFY(QFile(p).size() > 1000);
    }
  }

  void sessionRoundTrip() {
    QTemporaryDir dir;
    const QString path = dir.filePath("s.smcsession"), recipe = dir.filePath("r.smcsession");
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    type_into(w, "duration_s", "0.3");
    type_into(w, "hosm_lambda", "0.2");
    QVERIFY(run_and_wait(w) > 0);
    w.scenarioPanel()->controllerCombo()->setCurrentText("slotine");
    QVERIFY(run_and_wait(w) > 0);
    w.runs()->rename(w.runs()->runs().front()->id, "my HOSM");
    w.runs()->set_baseline(w.runs()->runs().front()->id, true);
    w.runs()->set_visible(w.runs()->runs().back()->id, false);
    w.plots()->setCurrentIndex(3);
    w.cursorPanel()->set_cursor(0, 0.05);
    w.cursorPanel()->set_cursor(1, 0.25);
    w.plots()->set_frozen(true);
    w.plots()->main_figure()->set_x_range(QCPRange(0.02, 0.2));
    QCOMPARE(w.save_session(path, true), QString());
    QCOMPARE(w.save_session(recipe, false), QString());

    for (const QString& p : {path, recipe}) {
      MainWindow v(false);
      v.set_quiet(true);
      v.show();
      QSignalSpy idle(&v, &MainWindow::idle);
      QCOMPARE(v.open_session(p), QString());
      if (p == recipe)
        QTRY_VERIFY_WITH_TIMEOUT(!idle.isEmpty(), 60000);  // runs without data are re-simulated
      QCOMPARE(smc::model::scenario_to_json(v.scenarioPanel()->scenario()),
               smc::model::scenario_to_json(w.scenarioPanel()->scenario()));
      QCOMPARE(v.runs()->runs().size(), w.runs()->runs().size());
      for (std::size_t k = 0; k < w.runs()->runs().size(); ++k) {
        const auto& a = *w.runs()->runs()[k];
        const auto& b = *v.runs()->runs()[k];
        QCOMPARE(b.name, a.name);
        QCOMPARE(b.colour, a.colour);
        QCOMPARE(b.visible, a.visible);
        QCOMPARE(b.baseline, a.baseline);
        QCOMPARE(smc::model::scenario_to_json(b.scenario), smc::model::scenario_to_json(a.scenario));
        QCOMPARE(b.samples.size(), a.samples.size());
        QVERIFY(std::memcmp(b.samples.data(), a.samples.data(),
                            a.samples.size() * sizeof(smc::model::Sample)) == 0 ||
                samples_equal(a.samples, b.samples));
        QCOMPARE(b.metrics.theta_err_rms_rad, a.metrics.theta_err_rms_rad);
        QCOMPARE(b.metrics.chattering_tv_A_per_s, a.metrics.chattering_tv_A_per_s);
      }
      QCOMPARE(v.plots()->currentIndex(), 3);
      QCOMPARE(v.cursorPanel()->t_a(), 0.05);
      QCOMPARE(v.cursorPanel()->t_b(), 0.25);
      QVERIFY(v.plots()->frozen());
      QCOMPARE(v.plots()->main_figure()->x_range().lower, 0.02);
      QCOMPARE(v.plots()->main_figure()->x_range().upper, 0.2);
    }
  }

  void brokenSessionGivesError() {
    QTemporaryDir dir;
    MainWindow w(false);
    w.set_quiet(true);
    type_into(w, "duration_s", "0.1");
    QVERIFY(run_and_wait(w) > 0);
    const QString good = dir.filePath("good.smcsession");
    QCOMPARE(w.save_session(good, true), QString());
    QFile f(good);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QByteArray bytes = f.readAll();
    f.close();
    auto write = [&](const QString& name, const QByteArray& b) {
      QFile o(dir.filePath(name));
      o.open(QIODevice::WriteOnly);
      o.write(b);
      return dir.filePath(name);
    };
    MainWindow v(false);
    v.set_quiet(true);
    const QString e1 = v.open_session(write("cut.smcsession", bytes.left(bytes.size() / 2)));
    QVERIFY2(e1.contains("truncated or corrupt"), qPrintable(e1));
    // (Saved sessions are CBOR or indented JSON since version 2: a newer one written here.)
    const QByteArray newer = R"({"format":"smc-workbench-session","version":99})";
    const QString e2 = v.open_session(write("newer.smcsession", newer));
    QVERIFY2(e2.contains("newer version"), qPrintable(e2));
    const QString e3 = v.open_session(write("other.smcsession", "{\"format\":\"something\"}"));
    QVERIFY2(e3.contains("not a session file"), qPrintable(e3));
    QVERIFY(v.runs()->runs().empty());
  }

  void cursorDeltasAreSampleDifferences() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    type_into(w, "duration_s", "0.5");
    QVERIFY(run_and_wait(w) > 0);
    const auto& run = last_run(w);
    w.cursorPanel()->set_cursor(0, 0.1234);
    w.cursorPanel()->set_cursor(1, 0.4321);
    auto index_at = [&](double t) {  // independent of the product's binary search
      std::size_t k = 0;
      for (std::size_t i = 0; i < run.samples.size(); ++i)
        if (run.samples[i].t_s <= t) k = i;
      return k;
    };
    const auto& a = run.samples[index_at(0.1234)];
    const auto& b = run.samples[index_at(0.4321)];
    QTableWidget* t = w.cursorPanel()->table();
    const auto traces = smc::ui::PlotPanels::main_traces();
    QCOMPARE(t->rowCount(), static_cast<int>(traces.size()));
    for (int r = 0; r < t->rowCount(); ++r) {
      const auto f = traces[static_cast<std::size_t>(r)].field;
      QCOMPARE(t->item(r, 1)->text(), traces[static_cast<std::size_t>(r)].label);
      QCOMPARE(t->item(r, 2)->data(Qt::UserRole).toDouble(), a.*f);
      QCOMPARE(t->item(r, 3)->data(Qt::UserRole).toDouble(), b.*f);
      QCOMPARE(t->item(r, 4)->data(Qt::UserRole).toDouble(), b.*f - a.*f);
    }
  }

  void autoRerunReplacesLiveRunKeepsBaseline() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    w.autoRerunAction()->setChecked(true);
    auto settled = [&](double W) {
      const auto& rs = w.runs()->runs();
      return !w.running() && !rs.empty() && rs.back()->complete && rs.back()->scenario.gains.hosm_W == W;
    };
    type_into(w, "duration_s", "0.2");  // an edit: one debounced live run
    QTRY_VERIFY_WITH_TIMEOUT(settled(8.0), 20000);
    QCOMPARE(w.runs()->runs().size(), std::size_t{1});
    const int baseline = w.runs()->runs().front()->id;
    w.runs()->set_baseline(baseline, true);
    type_into(w, "hosm_W", "9");
    QTRY_VERIFY_WITH_TIMEOUT(settled(9.0), 20000);
    type_into(w, "hosm_W", "12");
    QTRY_VERIFY_WITH_TIMEOUT(settled(12.0), 20000);
    QCOMPARE(w.runs()->runs().size(), std::size_t{2});  // the baseline and the latest live run
    QCOMPARE(w.runs()->runs().front()->id, baseline);
    QVERIFY(w.runs()->runs().back()->live);
  }

  void sliderDragChangesFieldAndScenario() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    type_into(w, "duration_s", "0.2");
    auto* editor = w.scenarioPanel()->gainEditor();
    QSlider* slider = editor->slider("hosm_W");
    QLineEdit* field = editor->field("hosm_W");
    QVERIFY(slider && field);
    QVERIFY(slider->isVisible());
    QVERIFY(!editor->slider("hosm_form"));  // integer switches have no slider
    QCOMPARE(field->text(), QString("8"));
    QCOMPARE(slider->value(), smc::ui::ParamForm::kSliderSteps / 2);  // log span 1.6 .. 40 around 8

    // A drag (press, moves, release) with auto re-run on: the field and the scenario follow every
    // move, the edits are re-simulated (coalesced) and the last value's live run is the one kept.
    w.autoRerunAction()->setChecked(true);
    slider->setSliderDown(true);
    for (int pos : {560, 620, 680, 750}) {
      slider->setSliderPosition(pos);
      const double W = 1.6 * std::pow(25.0, pos / double(smc::ui::ParamForm::kSliderSteps));
      QVERIFY2(std::abs(field->text().toDouble() - W) <= 1e-3 * W, qPrintable(field->text()));
      QCOMPARE(w.scenarioPanel()->scenario().gains.hosm_W, field->text().toDouble());
    }
    slider->setSliderDown(false);
    QCOMPARE(field->text(), QString("17.89"));  // 1.6 * 25^0.75 = 17.889, four digits
    QCOMPARE(w.scenarioPanel()->scenario().gains.hosm_W, 17.89);
    QCOMPARE(slider->value(), 750);  // the span is fixed: the knob stays
    QTRY_VERIFY_WITH_TIMEOUT(!w.running() && !w.runs()->runs().empty() && w.runs()->runs().back()->complete &&
                                 w.runs()->runs().back()->scenario.gains.hosm_W == 17.89,
                             20000);
    QCOMPARE(w.runs()->runs().size(), std::size_t{1});  // live runs replaced each other
    QVERIFY(w.runs()->runs().back()->live);

    // The keyboard moves it too (Page Up: 1/20 of the span up).
    QTest::keyClick(slider, Qt::Key_PageUp);
    const double W = w.scenarioPanel()->scenario().gains.hosm_W;
    QVERIFY2(W > 17.89 && W < 40.0, qPrintable(QString::number(W)));
    QCOMPARE(field->text().toDouble(), W);

    // Typing moves the slider (the span re-centred only for a value outside it).
    type_into(w, "hosm_W", "2.53");
    QCOMPARE(slider->value(), smc::ui::ParamForm::slider_position({1.6, 40.0, true}, 2.53));
    // Invalid text: the slider is disabled until the field is valid again.
    type_into(w, "hosm_W", "-1");
    QVERIFY(!slider->isEnabled());
    type_into(w, "hosm_W", "8");
    QVERIFY(slider->isEnabled());
    w.autoRerunAction()->setChecked(false);
    QTRY_VERIFY_WITH_TIMEOUT(!w.running(), 20000);
  }

  void presetSetsLoadCondition() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    const QString dir = smc::ui::presets_dir();
    QVERIFY2(!dir.isEmpty(), qPrintable(smc::ui::preset_search_dirs().join(", ")));
    const QStringList files = QDir(dir).entryList({"*.json"}, QDir::Files, QDir::Name);
    QMenu* menu = w.presetsMenu();
    QStringList names;
    for (auto* a : menu->actions()) names << a->text();
    QStringList want;
    for (const QString& f : files) want << f.chopped(5);
    QCOMPARE(names, want);
    QVERIFY(names.contains("paper-dcload") && names.contains("paper-inertia"));

    auto pick = [&](const QString& name) {
      for (auto* a : menu->actions())
        if (a->text() == name) {
          a->trigger();
          return true;
        }
      return false;
    };
    using smc::model::LoadCondition;
    auto* panel = w.scenarioPanel();
    QVERIFY(pick("paper-dcload"));
    QCOMPARE(panel->scenario().load.condition, static_cast<double>(LoadCondition::dc_load));
    QCOMPARE(panel->loadCombo()->currentData().toInt(), static_cast<int>(LoadCondition::dc_load));
    QCOMPARE(panel->scenario().load.T0_N_m, smc::model::load_preset(LoadCondition::dc_load).T0_N_m);
    QVERIFY(w.runAction()->isEnabled());
    QVERIFY(pick("paper-inertia"));
    QCOMPARE(panel->scenario().load.condition, static_cast<double>(LoadCondition::high_inertia));
    QCOMPARE(panel->loadCombo()->currentData().toInt(), static_cast<int>(LoadCondition::high_inertia));
    QVERIFY(pick("paper"));
    QCOMPARE(panel->scenario().load.condition, static_cast<double>(LoadCondition::nominal));
    QVERIFY(w.last_error().isEmpty());
  }

  void referenceComboOffersTable() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    auto* panel = w.scenarioPanel();
    QComboBox* combo = panel->referenceCombo();
    QCOMPARE(combo->findText("table"), -1);  // no table: not offered
    QTemporaryDir dir;
    const QString csv = dir.filePath("ref.csv");
    QVERIFY(write_text(csv, "# t [s], theta [rad]\nt,theta\n0,0\n0.25,0.5\n0.5,1\n1,1\n"));
    QCOMPARE(w.import_reference_csv(csv), QString());
    QVERIFY(combo->findText("table") >= 0);
    QCOMPARE(combo->currentText(), QString("table"));
    auto s = panel->scenario();
    QCOMPARE(s.reference.ref_kind, static_cast<double>(smc::control::ReferenceKind::table));
    QVERIFY(s.reference_table.has_value());
    QCOMPARE(s.reference_table->t.size(), std::size_t{4});
    QCOMPARE(s.reference_table->theta[2], 1.0);
    QVERIFY(w.runAction()->isEnabled());

    // The run follows the table: theta_ref at a node is the node's theta.
    type_into(w, "duration_s", "0.6");
    const int id = run_and_wait(w);
    QVERIFY(id > 0);
    const auto& run = *w.runs()->find(id);
    QCOMPARE(run.samples[smc::ui::sample_index_at(run.samples, 0.5)].t_s, 0.5);
    QVERIFY(std::abs(run.samples[smc::ui::sample_index_at(run.samples, 0.5)].theta_ref_rad - 1.0) < 1e-12);

    // A broken table is refused with its line; the scenario keeps the previous one.
    const QString bad = dir.filePath("bad.csv");
    QVERIFY(write_text(bad, "0,0\n0.5,1\n0.5,2\n"));
    const QString e = w.import_reference_csv(bad);
    QVERIFY2(e.contains("line 3"), qPrintable(e));
    QCOMPARE(panel->scenario().reference_table->t.size(), std::size_t{4});

    // Another kind keeps the table on offer; the paper values have none: no longer offered.
    combo->setCurrentIndex(combo->findText("step"));
    QCOMPARE(panel->scenario().reference.ref_kind, static_cast<double>(smc::control::ReferenceKind::step));
    QVERIFY(combo->findText("table") >= 0);
    panel->resetToPaper();
    QCOMPARE(combo->findText("table"), -1);

    // A scenario file with a table: offered and selected.
    auto with_table = smc::model::paper_scenario();
    with_table.reference_table = s.reference_table;
    with_table.reference.ref_kind = static_cast<double>(smc::control::ReferenceKind::table);
    const QString file = dir.filePath("table.json");
    QVERIFY(write_text(file, QByteArray::fromStdString(smc::model::scenario_to_json(with_table))));
    QCOMPARE(w.load_scenario_file(file), QString());
    QCOMPARE(combo->currentText(), QString("table"));
    QCOMPARE(panel->scenario().reference.ref_kind, static_cast<double>(smc::control::ReferenceKind::table));
    QVERIFY(w.runAction()->isEnabled());
  }

  void hiddenFigureCatchesUpWhenShown() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    type_into(w, "duration_s", "0.5");
    const int id = run_and_wait(w);
    QVERIFY(id > 0);
    // Only the figure on screen is drawn while data arrives; the References tab autoscales when shown.
    w.plots()->setCurrentIndex(1);
    auto* refs = w.plots()->time_figures()[1];
    double hi = -1e300, lo = 1e300;
    for (const auto& smp : w.runs()->find(id)->samples) {
      hi = std::max(hi, smp.theta_rad);
      lo = std::min(lo, smp.theta_rad);
    }
    const QCPRange y = refs->panel(0)->axis(QCPAxis::atLeft)->range();
    QVERIFY2(y.lower <= lo && y.upper >= hi && y.size() < 3.0 * (hi - lo + 1e-3),
             qPrintable(QString("%1 .. %2 for data %3 .. %4").arg(y.lower).arg(y.upper).arg(lo).arg(hi)));
    QCOMPARE(refs->x_range(), w.plots()->main_figure()->x_range());
  }

 private:
  static bool samples_equal(const std::vector<smc::model::Sample>& a,
                            const std::vector<smc::model::Sample>& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      for (const auto& c : smc::model::kSampleColumns)
        if (a[i].*c.field != b[i].*c.field) return false;
      if (a[i].flags != b[i].flags) return false;
    }
    return true;
  }

  static std::vector<const smc::model::Sample*> in_range(const std::vector<smc::model::Sample>& s, double lo,
                                                         double hi) {
    std::vector<const smc::model::Sample*> out;
    for (const auto& x : s)
      if (x.t_s >= lo && x.t_s <= hi) out.push_back(&x);
    return out;
  }

  static void check_csv(const QString& path, const std::vector<smc::model::Sample>& samples, double lo,
                        double hi) {
    QFile f(path);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QList<QByteArray> lines = f.readAll().split('\n');
    QCOMPARE(lines.front().toStdString(), smc::model::sample_csv_header());
    const auto want = in_range(samples, lo, hi);
    QVERIFY(!want.empty());
    QCOMPARE(static_cast<std::size_t>(lines.size() - 2), want.size());  // header + trailing empty line
    for (std::size_t i = 0; i < want.size(); ++i) {
      const QList<QByteArray> cells = lines[static_cast<qsizetype>(i) + 1].split(',');
      QCOMPARE(static_cast<std::size_t>(cells.size()), std::size(smc::model::kSampleColumns) + 1);
      for (std::size_t c = 0; c < std::size(smc::model::kSampleColumns); ++c)
        QCOMPARE(std::strtod(cells[static_cast<qsizetype>(c)].constData(), nullptr),
                 want[i]->*(smc::model::kSampleColumns[c].field));
      QCOMPARE(cells.back().toUInt(), want[i]->flags);
    }
  }

  static void check_mat(const QString& path, const std::vector<smc::model::Sample>& samples, double lo,
                        double hi) {
    mat_t* mat = Mat_Open(path.toLocal8Bit().constData(), MAT_ACC_RDONLY);
    QVERIFY(mat);
    const auto want = in_range(samples, lo, hi);
    for (const auto& c : smc::model::kSampleColumns) {
      matvar_t* v = Mat_VarRead(mat, c.name);
      QVERIFY2(v, c.name);
      QCOMPARE(v->class_type, MAT_C_DOUBLE);
      QCOMPARE(v->rank, 2);
      QCOMPARE(v->dims[0] * v->dims[1], want.size());
      const auto* d = static_cast<const double*>(v->data);
      bool same = true;
      for (std::size_t i = 0; i < want.size(); ++i) same = same && d[i] == want[i]->*(c.field);
      Mat_VarFree(v);
      QVERIFY2(same, c.name);
    }
    matvar_t* s = Mat_VarRead(mat, "scenario");
    QVERIFY(s && s->class_type == MAT_C_CHAR);
    Mat_VarFree(s);
    Mat_Close(mat);
  }
};

QTEST_MAIN(TestWorkbench)
#include "test_workbench.moc"
