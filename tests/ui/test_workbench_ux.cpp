// The workbench as engineers use it (issue 13): live re-runs only of complete, valid entries and a
// stale mark otherwise; the wheel never changes a value of the Scenario dock; sliders over a fixed
// span; validation messages in the form, not only in tooltips; switches as lists of choices.
// Driven headless like tests/ui/test_workbench.cpp.
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QFont>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QScrollArea>
#include <QSet>
#include <QSignalSpy>
#include <QSlider>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>
#include <QWheelEvent>
#include <cmath>

#include "model/param_table.h"
#include "model/scenario_io.h"
#include "ui/cursors.h"
#include "ui/main_window.h"
#include "ui/metrics_table.h"
#include "ui/param_form.h"
#include "ui/param_rows.h"
#include "ui/plot_panels.h"
#include "ui/run_list_model.h"
#include "ui/scenario_panel.h"

#include "tests/support/workbench_input.h"

using smc::test::settled;
using smc::test::type_and_return;
using smc::test::type_keys;
using smc::ui::MainWindow;
using smc::ui::ParamForm;

namespace {

// Sends a wheel event; true if the widget accepted it. QApplication passes an ignored wheel event
// on to the parents only when it is spontaneous (from the window system), which a test cannot
// make without private headers: the spy then sees it by being sent what the widget ignored.
bool wheel(QWidget* target, int notches) {
  const QPointF pos(target->width() / 2.0, target->height() / 2.0);
  QWheelEvent e(pos, target->mapToGlobal(pos), QPoint(), QPoint(0, 120 * notches), Qt::NoButton,
                Qt::NoModifier, Qt::NoScrollPhase, false);
  QApplication::sendEvent(target, &e);
  return e.isAccepted();
}

}  // namespace

class TestWorkbenchUx : public QObject {
  Q_OBJECT
 private slots:
  // Defect 5: "1e9" typed with auto re-run on ran W = 1 (the partial "1"), "1e400" ran W = 10000.
  void autoRerunNeverSimulatesPartialOrInvalidEntries() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    type_and_return(w, "duration_s", "0.2");
    w.autoRerunAction()->setChecked(true);
    type_and_return(w, "hosm_W", "12");
    QTRY_VERIFY_WITH_TIMEOUT(settled(w) && !w.runs()->runs().empty(), 20000);
    QCOMPARE(w.runs()->runs().size(), std::size_t{1});
    QCOMPARE(w.runs()->runs().back()->scenario.gains.hosm_W, 12.0);
    QVERIFY(!w.staleBanner()->isVisible());

    auto simulated_W = [&] {
      QList<double> out;
      for (const auto& r : w.runs()->runs()) out << r->scenario.gains.hosm_W;
      return out;
    };
    for (const char* text : {"1e9", "1e400"}) {
      type_keys(w, "hosm_W", text);  // passes through "1" and "1e4", both valid
      QTest::qWait(300);             // well past the 30 ms debounce: a re-run would have started
      QTRY_VERIFY_WITH_TIMEOUT(settled(w), 20000);
      QCOMPARE(simulated_W(), QList<double>{12.0});
      QVERIFY(!w.runAction()->isEnabled());
      QVERIFY(w.staleBanner()->isVisible());
      QVERIFY2(w.staleBanner()->text().contains("invalid") && w.staleBanner()->text().contains("hosm_W"),
               qPrintable(w.staleBanner()->text()));
      const QModelIndex state = w.runs()->index(0, smc::ui::RunListModel::kState);
      QVERIFY2(w.runs()->data(state, Qt::DisplayRole).toString().contains("stale"),
               qPrintable(w.runs()->data(state, Qt::DisplayRole).toString()));
      QTest::keyClick(w.findChild<QLineEdit*>("hosm_W"), Qt::Key_Return);  // Return on an invalid value
      QTest::qWait(100);
      QTRY_VERIFY_WITH_TIMEOUT(settled(w), 20000);
      QCOMPARE(simulated_W(), QList<double>{12.0});
    }
    // A valid value typed but not committed: stale, not simulated; Return simulates it.
    type_keys(w, "hosm_W", "9");
    QTest::qWait(300);
    QCOMPARE(simulated_W(), QList<double>{12.0});
    QVERIFY(w.staleBanner()->isVisible());
    QVERIFY2(w.staleBanner()->text().contains("Return"), qPrintable(w.staleBanner()->text()));
    QTest::keyClick(w.findChild<QLineEdit*>("hosm_W"), Qt::Key_Return);
    QTRY_VERIFY_WITH_TIMEOUT(settled(w) && simulated_W() == QList<double>{9.0}, 20000);
    QVERIFY(!w.staleBanner()->isVisible());
    QVERIFY(!w.runs()->runs().back()->stale);
  }

  // Defect 8: three wheel notches over a slider in the dock changed W (a silent re-run).
  void wheelOverTheDockNeverChangesAValue() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    w.autoRerunAction()->setChecked(true);
    auto* panel = w.scenarioPanel();
    QSlider* slider = panel->gainEditor()->slider("hosm_W");
    QComboBox* controller = panel->controllerCombo();
    QVERIFY(slider && controller);
    auto* scroll = qobject_cast<QScrollArea*>(panel->parentWidget()->parentWidget());
    QVERIFY(scroll);
    QSignalSpy committed(panel, &smc::ui::ScenarioPanel::committed);
    const int pos = slider->value();
    for (QWidget* target : {static_cast<QWidget*>(slider), static_cast<QWidget*>(controller)}) {
      QVERIFY(!target->hasFocus());
      QCOMPARE(target->focusPolicy(), Qt::StrongFocus);  // the wheel does not focus it either
      QVERIFY(!wheel(target, -3));  // ignored: a real one goes on to the dock's scroll area
      QVERIFY(!wheel(target, 2));
    }
    QCOMPARE(slider->value(), pos);
    QCOMPARE(panel->scenario().gains.hosm_W, 8.0);
    QCOMPARE(controller->currentText(), QString("hosm"));
    QCOMPARE(committed.count(), 0);
    QVERIFY(w.runs()->runs().empty());
    // Once focused (clicked or tabbed to), the wheel changes the value as usual.
    slider->setFocus();
    if (slider->hasFocus()) {  // needs an active window, which a headless platform may not give
      QVERIFY(wheel(slider, 1));
      QVERIFY(slider->value() != pos);
    }
  }

  // Defect 8: sliders re-centred after each drag, so their position said nothing; 40 px was a decade.
  void sliderSpanIsFixedAroundTheDefault() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    auto* editor = w.scenarioPanel()->gainEditor();
    QSlider* slider = editor->slider("hosm_W");
    QLineEdit* field = editor->field("hosm_W");
    const int mid = ParamForm::kSliderSteps / 2;
    QCOMPARE(slider->value(), mid);  // the default, 8, at the centre tick
    const auto span = ParamForm::slider_span(
        smc::model::find_param(smc::control::controller_gain_table(), "hosm_W")->spec, 8.0);
    QVERIFY(span.log && span.hi / span.lo <= 25.0 + 1e-9);  // at most 1.4 decades over the track
    slider->setSliderDown(true);
    slider->setSliderPosition(750);
    slider->setSliderDown(false);
    QCOMPARE(slider->value(), 750);  // not re-centred: the knob stays where it was let go
    const double W = field->text().toDouble();
    QVERIFY2(std::abs(W - 8.0 * std::pow(5.0, 0.5)) < 0.01, qPrintable(field->text()));
    slider->setSliderDown(true);
    slider->setSliderPosition(mid);
    slider->setSliderDown(false);
    QCOMPARE(field->text(), QString("8"));  // back at the centre: back at the default
    // A typed value inside the span moves the knob, not the span; outside, the span follows it.
    type_and_return(w, "hosm_W", "16");
    QCOMPARE(slider->value(), ParamForm::slider_position(span, 16.0));
    type_and_return(w, "hosm_W", "400");
    QCOMPARE(slider->value(), mid);
    type_and_return(w, "hosm_W", "4");
    QCOMPARE(slider->value(), ParamForm::slider_position(span, 4.0));
  }

  // Defect 9: the message was only a tooltip; "5,5" was "not a number"; HOSM form a number field;
  // "eq. 8 fails ... lambda_min = inf" unexplained.
  void validationMessagesAreInline() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    auto* editor = w.scenarioPanel()->gainEditor();
    QLabel* msg = editor->message("hosm_W");
    QVERIFY(msg && msg->isHidden());
    type_keys(w, "hosm_W", "abc");
    QVERIFY(!msg->isHidden());
    const QString want = "hosm_W (W): 'abc' is not a number; allowed range (0, 10000] 1/s";
    QCOMPARE(msg->text(), want);
    QVERIFY(editor->field("hosm_W")->toolTip().startsWith(want + "\n"));
    QCOMPARE(w.scenarioPanel()->errors().value(0), want);
    type_keys(w, "hosm_W", "-1");
    QVERIFY2(msg->text().contains("below") && msg->text().contains("(0, 10000] 1/s"),
             qPrintable(msg->text()));
    type_keys(w, "hosm_W", "5.5");
    QVERIFY(msg->isHidden());
    QCOMPARE(w.scenarioPanel()->scenario().gains.hosm_W, 5.5);
  }

  void decimalCommaIsRefusedWithTheFix() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    type_keys(w, "hosm_W", "5,5");
    QVERIFY(!w.runAction()->isEnabled());
    const QString m = w.scenarioPanel()->gainEditor()->message("hosm_W")->text();
    QVERIFY2(m.contains("use a point as the decimal separator: 5.5") && m.contains("(0, 10000]"),
             qPrintable(m));
    QCOMPARE(smc::ui::decimal_comma_hint("1,2,3"), QString());  // not a decimal comma: just not a number
    QCOMPARE(smc::ui::decimal_comma_hint("abc"), QString());
  }

  void switchesAreChoicesFromTheTable() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    auto* editor = w.scenarioPanel()->gainEditor();
    QVERIFY(!editor->field("hosm_form"));
    QComboBox* form = editor->choice("hosm_form");
    QVERIFY(form);
    QCOMPARE(form->count(), 2);
    QCOMPARE(form->itemData(0).toInt(), 0);
    QCOMPARE(form->itemData(1).toInt(), 1);
    QVERIFY2(form->itemText(0).contains("eq. 7") && form->itemText(1).contains("eq. 12"),
             qPrintable(form->itemText(0) + " | " + form->itemText(1)));
    QCOMPARE(form->currentIndex(), 0);
    QSignalSpy committed(w.scenarioPanel(), &smc::ui::ScenarioPanel::committed);
    form->setCurrentIndex(1);
    QCOMPARE(w.scenarioPanel()->scenario().gains.hosm_form, 1.0);
    QCOMPARE(committed.count(), 1);
    // Any integer switch of the tables whose help names each value: the same list, nothing by hand.
    const auto* ff = smc::model::find_param(smc::control::controller_gain_table(), "ppi_speed_ff");
    const auto ff_choices = smc::ui::param_choices(ff->spec);
    QCOMPARE(ff_choices.size(), std::size_t{2});
    QCOMPARE(ff_choices[0].value, 0);
    const auto* W = smc::model::find_param(smc::control::controller_gain_table(), "hosm_W");
    QVERIFY(smc::ui::param_choices(W->spec).empty());
  }

  void gainConditionSaysWhatItMeans() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    auto* panel = w.scenarioPanel();
    const QString verdict = panel->gainConditionLabel()->text();
    QVERIFY2(verdict.contains("fails"), qPrintable(verdict));  // the paper's gains (the defect as filed)
    const QString help = panel->gainConditionHelp()->text();
    QVERIFY2(help.contains("sufficient") && help.contains("No guarantee"), qPrintable(help));
    if (verdict.contains("&infin;")) QVERIFY2(help.contains("W above"), qPrintable(help));
    QVERIFY(!verdict.contains("= inf"));
  }

  // Defect 2: colours were handed out in turn, so after a few re-runs the live run took the
  // baseline's colour; the baseline looked like any other run.
  void newRunsNeverTakeAColourInUse() {
    smc::ui::RunListModel runs;
    smc::ui::Run base;
    base.baseline = true;
    const int b = runs.add(base);
    const QColor baseline_colour = runs.find(b)->colour;
    int live = -1;
    for (int k = 0; k < 25; ++k) {  // auto re-runs: each replaces the previous live run
      if (live >= 0) runs.remove(live);
      smc::ui::Run r;
      r.live = true;
      live = runs.add(r);
      QVERIFY2(runs.find(live)->colour != baseline_colour, qPrintable(QString("re-run %1").arg(k)));
    }
    // Up to the palette's size, every run on screen has its own colour.
    for (int k = 0; k < 8; ++k) runs.add(smc::ui::Run{});
    QSet<QRgb> colours;
    for (const auto& r : runs.runs()) colours.insert(r->colour.rgb());
    QCOMPARE(colours.size(), 10);
  }

  void baselineIsDrawnDifferently() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    type_and_return(w, "duration_s", "0.1");
    QSignalSpy done(&w, &MainWindow::runFinished);
    w.runAction()->trigger();
    w.runAction()->trigger();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 2, 20000);
    const int a = w.runs()->runs()[0]->id, b = w.runs()->runs()[1]->id;
    w.runs()->set_baseline(a, true);
    auto* fig = w.plots()->main_figure();
    for (int k = 0; k < fig->panel_count(); ++k) {
      for (auto* g : fig->graphs(a, k)) {
        QCOMPARE(g->scatterStyle().shape(), QCPScatterStyle::ssDiamond);
        QVERIFY2(g->name().contains("baseline"), qPrintable(g->name()));
      }
      for (auto* g : fig->graphs(b, k)) {
        QCOMPARE(g->scatterStyle().shape(), QCPScatterStyle::ssNone);
        QVERIFY(!g->name().contains("baseline"));
      }
    }
    QVERIFY(w.runs()->data(w.runs()->index(0, 0), Qt::FontRole).value<QFont>().bold());
    w.runs()->set_baseline(a, false);
    for (auto* g : fig->graphs(a, 0)) QCOMPARE(g->scatterStyle().shape(), QCPScatterStyle::ssNone);
  }

  // Defect 6: the Key gains column truncated and hid the changed gain; legends said "#N hosm";
  // duplicates were not flagged; no way back into the editor; re-runs used up run numbers.
  void runsSayWhatDiffersFromTheBaseline() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    type_and_return(w, "duration_s", "0.1");
    auto run = [&] {
      QSignalSpy done(&w, &MainWindow::runFinished);
      w.runAction()->trigger();
      return done.wait(20000) ? done.takeFirst().at(0).toInt() : -1;
    };
    const int a = run();
    type_and_return(w, "hosm_W", "12");
    const int b = run();
    const int c = run();  // the same scenario again
    QVERIFY(a > 0 && b > 0 && c > 0);
    auto* runs = w.runs();
    auto cell = [&](int id, int col, int role = Qt::DisplayRole) {
      for (int row = 0; row < runs->rowCount(); ++row)
        if (runs->id_at(row) == id) return runs->data(runs->index(row, col), role).toString();
      return QString();
    };
    using M = smc::ui::RunListModel;
    // No baseline: against the paper's values.
    QCOMPARE(cell(a, M::kGains), QString::fromUtf8("duration 2 s \u2192 0.1 s"));
    QCOMPARE(cell(b, M::kGains), QString::fromUtf8("W 8 \u2192 12, duration 2 s \u2192 0.1 s"));
    runs->set_baseline(a, true);
    QCOMPARE(cell(a, M::kGains), QString("(baseline)"));
    QCOMPARE(cell(b, M::kGains), QString::fromUtf8("W 8 \u2192 12"));
    QVERIFY2(cell(b, M::kGains, Qt::ToolTipRole).contains("baseline #1 hosm") &&
                 cell(b, M::kGains, Qt::ToolTipRole).contains("W=12") &&
                 cell(b, M::kGains, Qt::ToolTipRole).contains("lambda=0.1"),
             qPrintable(cell(b, M::kGains, Qt::ToolTipRole)));
    QVERIFY2(cell(c, M::kState).contains("same as #2 hosm"), qPrintable(cell(c, M::kState)));
    QVERIFY(!cell(b, M::kState).contains("same as"));
    // Legends: the name and what differs.
    for (auto* g : w.plots()->main_figure()->graphs(b, 0)) QCOMPARE(g->name(), QString("#2 hosm  W=12"));
    for (auto* g : w.plots()->main_figure()->graphs(a, 0)) QCOMPARE(g->name(), QString("#1 hosm (baseline)"));
    // Back into the editor.
    type_and_return(w, "hosm_W", "30");
    QVERIFY(w.load_run_into_editor(b));
    QCOMPARE(w.scenarioPanel()->scenario().gains.hosm_W, 12.0);
    QCOMPARE(w.scenarioPanel()->gainEditor()->field("hosm_W")->text(), QString("12"));
    QVERIFY(!w.load_run_into_editor(9999));
  }

  void liveReRunsKeepTheirNumber() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    type_and_return(w, "duration_s", "0.1");
    w.autoRerunAction()->setChecked(true);
    for (const char* W : {"9", "10", "11"}) {
      type_and_return(w, "hosm_W", W);
      QTRY_VERIFY_WITH_TIMEOUT(settled(w) && !w.runs()->runs().empty() &&
                                   w.runs()->runs().back()->scenario.gains.hosm_W == QString(W).toDouble(),
                               20000);
      QCOMPARE(w.runs()->runs().size(), std::size_t{1});
      QCOMPARE(w.runs()->runs().back()->name, QString("#1 hosm"));
    }
    w.autoRerunAction()->setChecked(false);
    QSignalSpy done(&w, &MainWindow::runFinished);
    w.runAction()->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(!done.isEmpty(), 20000);
    QCOMPARE(w.runs()->runs().back()->name, QString("#2 hosm"));
  }

  // Defect 4: two legend entries per run spilled into the s panel; ~70-character hardware names;
  // 15 Friction entries for three runs; legends could not be moved or hidden; no context menu.
  void legendsStayInsideTheirPanels() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    const QString long_name = "HW hosm 127.0.0.1:5556 firmware smc-target 0.2.0 tick 5000 Hz run 12 of 12";
    for (int k = 0; k < 8; ++k) {
      smc::ui::Run r;
      r.name = long_name + QString::number(k);
      r.complete = true;
      w.runs()->add(std::move(r));
    }
    for (auto* fig : w.plots()->time_figures()) {
      w.plots()->setCurrentWidget(fig);  // a hidden tab has no size to lay out in
      fig->replot();
      for (int k = 0; k < fig->panel_count(); ++k) {
        QCPLegend* lg = fig->panel_legend(k);
        const std::size_t traces = fig->panel_defs()[static_cast<std::size_t>(k)].traces.size();
        // One entry per run, plus one per line style where a panel has several traces.
        std::size_t entries = 0;  // cells of the legend's grid may be empty
        for (int i = 0; i < lg->itemCount(); ++i) entries += lg->item(i) ? 1 : 0;
        QCOMPARE(entries, 8 + (traces > 1 ? traces : 0));
        const QRect panel =
            fig->panel(k)->rect().adjusted(-1, -1, 1, 1);  // the inset is flush with the frame
        const QRect box = lg->outerRect();
        QVERIFY2(panel.contains(box),
                 qPrintable(QString("panel %1 of %2: legend %3x%4 at %5,%6 in %7x%8 at %9,%10")
                                .arg(k)
                                .arg(fig->objectName())
                                .arg(box.width())
                                .arg(box.height())
                                .arg(box.x())
                                .arg(box.y())
                                .arg(panel.width())
                                .arg(panel.height())
                                .arg(panel.x())
                                .arg(panel.y())));
        for (int i = 0; i < lg->itemCount(); ++i)
          if (auto* item = lg->item(i) ? qobject_cast<QCPPlottableLegendItem*>(lg->item(i)) : nullptr)
            QVERIFY(QFontMetrics(lg->font()).horizontalAdvance(item->plottable()->name()) <=
                    smc::ui::StackedPlot::kLegendWidth_px + 2);
      }
    }
    // The menu moves and hides them (popup(), not exec(): driven through its actions).
    auto* fig = w.plots()->main_figure();
    QMenu* menu = fig->make_context_menu();
    QStringList texts;
    for (auto* a : menu->actions()) texts << a->text();
    QVERIFY2(texts.contains("Hide legend") && texts.contains("Legend top left") &&
                 texts.contains("Autoscale") && texts.contains("Copy image"),
             qPrintable(texts.join(", ")));
    for (auto* a : menu->actions())
      if (a->text() == "Hide legend") a->trigger();
    for (int k = 0; k < fig->panel_count(); ++k) QVERIFY(!fig->panel_legend(k)->visible());
    fig->set_legend_place(smc::ui::StackedPlot::LegendPlace::bottom_left);
    fig->replot();
    QVERIFY(fig->panel_legend(2)->visible());
    QCOMPARE(fig->panel_legend(2)->outerRect().left(), fig->panel(2)->rect().left());
    delete menu;
  }

  // Defect 3: after "Run all controllers" sgn's +-9 A band swamped the current axis, and hiding sgn
  // did not rescale it.
  void hidingARunRescalesTheAxes() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    type_and_return(w, "duration_s", "0.5");
    QSignalSpy idle(&w, &MainWindow::idle);
    QVERIFY(w.run_all_controllers());
    QTRY_VERIFY_WITH_TIMEOUT(!idle.isEmpty(), 60000);
    auto* fig = w.plots()->main_figure();
    QCPAxis* current = fig->panel(2)->axis(QCPAxis::atLeft);
    const double all = current->range().size();
    double hi = 0;  // |i*_qse|, |i_qse| of the runs other than sgn
    int sgn = -1;
    for (const auto& r : w.runs()->runs()) {
      if (r->scenario.controller == smc::control::ControllerKind::sgn) {
        sgn = r->id;
        continue;
      }
      for (const auto& x : r->samples) hi = std::max({hi, std::abs(x.i_qse_ref_A), std::abs(x.i_qse_A)});
    }
    QVERIFY(sgn > 0);
    w.runs()->set_visible(sgn, false);
    const QCPRange r = current->range();
    QVERIFY2(r.size() < all && r.upper < 1.2 * hi + 0.1 && r.lower > -1.2 * hi - 0.1,
             qPrintable(QString("%1 .. %2 (was %3 wide; others within +-%4)")
                            .arg(r.lower)
                            .arg(r.upper)
                            .arg(all)
                            .arg(hi)));
    w.runs()->set_visible(sgn, true);
    QCOMPARE(current->range().size(), all);
  }

  // Defect 11: Clear removed 7 runs at once, no undo; no undo for gain edits; no "Save scenario";
  // the metrics of a stopped partial run sat beside complete runs unflagged.
  void clearAndGainEditsAreUndoable() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    type_and_return(w, "duration_s", "0.1");
    QSignalSpy done(&w, &MainWindow::runFinished);
    for (int k = 0; k < 3; ++k) w.runAction()->trigger();
    QTRY_COMPARE_WITH_TIMEOUT(done.count(), 3, 20000);
    w.runs()->set_baseline(w.runs()->runs().front()->id, true);
    QStringList names;
    for (const auto& r : w.runs()->runs()) names << r->name;
    const std::size_t samples = w.runs()->runs().back()->samples.size();
    w.clear_runs();
    QCOMPARE(w.runs()->runs().size(), std::size_t{1});
    QVERIFY(w.undoStack()->canUndo());
    w.undoStack()->undo();
    QStringList back;
    for (const auto& r : w.runs()->runs()) back << r->name;
    QCOMPARE(back, names);
    QCOMPARE(w.runs()->runs().back()->samples.size(), samples);
    QVERIFY(w.runs()->runs().back()->complete);
    QCOMPARE(w.plots()->main_figure()->graphs(w.runs()->runs().back()->id, 0).front()->dataCount(),
             static_cast<int>(samples));
    w.undoStack()->redo();
    QCOMPARE(w.runs()->runs().size(), std::size_t{1});
    w.undoStack()->undo();

    // Gain edits, one undo step per committed value.
    type_and_return(w, "hosm_W", "12");
    type_and_return(w, "hosm_W", "20");
    auto W = [&] { return w.scenarioPanel()->scenario().gains.hosm_W; };
    QCOMPARE(W(), 20.0);
    w.undoStack()->undo();
    QCOMPARE(W(), 12.0);
    QCOMPARE(w.scenarioPanel()->gainEditor()->field("hosm_W")->text(), QString("12"));
    w.undoStack()->undo();
    QCOMPARE(W(), 8.0);
    w.undoStack()->redo();
    QCOMPARE(W(), 12.0);
    QCOMPARE(w.runs()->runs().size(), std::size_t{3});  // edits do not touch the runs
  }

  void saveScenarioRoundTrips() {
    QTemporaryDir dir;
    MainWindow w(false);
    w.set_quiet(true);
    type_and_return(w, "hosm_W", "13.5");
    w.scenarioPanel()->gainEditor()->choice("hosm_form")->setCurrentIndex(1);
    const QString path = dir.filePath("s.json");
    QCOMPARE(w.save_scenario_file(path), QString());
    MainWindow v(false);
    v.set_quiet(true);
    QCOMPARE(v.load_scenario_file(path), QString());
    QCOMPARE(smc::model::scenario_to_json(v.scenarioPanel()->scenario()),
             smc::model::scenario_to_json(w.scenarioPanel()->scenario()));
    type_keys(w, "hosm_W", "-1");
    QVERIFY(w.save_scenario_file(dir.filePath("bad.json")).contains("hosm_W"));
  }

  void partialRunMetricsAreFlagged() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    type_and_return(w, "duration_s", "60");
    w.set_pacing(smc::ui::Pacing::real_time);
    QSignalSpy done(&w, &MainWindow::runFinished);
    w.runAction()->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(!w.runs()->runs().empty() && w.runs()->runs().back()->samples.size() > 100,
                             10000);
    w.stopAction()->trigger();
    QTRY_VERIFY_WITH_TIMEOUT(!done.isEmpty(), 10000);
    auto* t = w.metricsTable();
    QCOMPARE(t->rowCount(), 1);
    QVERIFY2(t->item(0, 0)->text().contains("partial: stopped") && t->item(0, 0)->text().contains("of 60 s"),
             qPrintable(t->item(0, 0)->text()));
    QVERIFY(t->value(w.runs()->runs().back()->name, 0).has_value());
  }

  // Defect 10 (in part): the cursor readout had no delta t nor 1/delta t.
  void cursorsShowTheirTimeDifference() {
    MainWindow w(false);
    w.set_quiet(true);
    w.show();
    w.cursorPanel()->set_cursor(0, 0.1);
    w.cursorPanel()->set_cursor(1, 0.35);
    const QString t = w.cursorPanel()->deltaLabel()->text();
    QVERIFY2(t.contains(QString::fromUtf8("\u0394t = B - A = 0.25 s")) && t.contains("= 4 Hz"),
             qPrintable(t));
    w.cursorPanel()->set_cursor(1, 0.1);
    QVERIFY(!w.cursorPanel()->deltaLabel()->text().contains("Hz"));  // no 1/0
  }
};

QTEST_MAIN(TestWorkbenchUx)
#include "test_workbench_ux.moc"
