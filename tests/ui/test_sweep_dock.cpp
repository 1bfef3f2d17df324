// The Sweep dock (issue 12 section 4), headless: sweeps defined in the dock run on worker threads and
// fill their plots with model/sweep's numbers for the same spec; Save results writes the CLI's
// results.csv byte for byte; Cancel stops while the UI thread keeps running; a clicked point becomes a
// run in the main plots with the row's metrics.
#include <qcustomplot.h>
#include <QComboBox>
#include <QDockWidget>
#include <QFile>
#include <QLabel>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>
#include <cmath>
#include <nlohmann/json.hpp>

#include "model/scenario_io.h"
#include "model/sweep.h"
#include "ui/main_window.h"
#include "ui/sweep_dock.h"
#include "ui/sweep_plots.h"

using nlohmann::json;
using smc::ui::SweepDock;
using smc::ui::SweepPlots;

namespace {

// Short runs (0.2 s of the paper scenario) keep the sweeps quick.
smc::model::Scenario short_base() {
  auto s = smc::model::paper_scenario();
  s.sim.duration_s = 0.2;
  return s;
}

json axis(const char* key, double from, double to, int count) {
  return json{{"key", key}, {"kind", "linear"}, {"from", from}, {"to", to}, {"count", count}};
}

json spec_doc(json axes, json controllers = json::array({"hosm"})) {
  return json{{"format", "smc-workbench-sweep"},
              {"version", 1},
              {"base", smc::model::scenario_to_json_value(short_base())},
              {"controllers", std::move(controllers)},
              {"axes", std::move(axes)}};
}

smc::model::SweepSpec spec_of(const json& doc) {
  auto s = smc::model::sweep_spec_from_json_value(doc, "");
  if (auto* e = std::get_if<std::string>(&s)) qFatal("spec: %s", e->c_str());
  return std::get<smc::model::SweepSpec>(s);
}

QByteArray read_all(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

double metric(const smc::model::Metrics& m, std::size_t i) {
  return m.*(smc::model::kMetricFields[i].field);
}

}  // namespace

class TestSweepDock : public QObject {
  Q_OBJECT
 private slots:
  void presets_are_listed();
  void spec_errors_name_the_key();
  void one_axis_fills_the_line_plot_with_the_cli_numbers();
  void two_axes_fill_the_heat_map();
  void monte_carlo_draws_boxes();
  void cancel_stops_while_the_ui_runs();
  void clicking_a_point_adds_its_run();
};

void TestSweepDock::presets_are_listed() {
  SweepDock dock([] { return short_base(); });
  QVERIFY(dock.select_preset("fig11-rho"));
  const auto spec = dock.build_spec();
  const auto* error = std::get_if<std::string>(&spec);
  QVERIFY2(!error, error ? error->c_str() : "");
  // The preset's own base (../scenarios/paper.json, relative to the preset) and its ten rho values.
  const auto& s = std::get<smc::model::SweepSpec>(spec);
  QCOMPARE(s.point_count(), std::size_t{10});
  QCOMPARE(s.base.sim.duration_s, smc::model::paper_scenario().sim.duration_s);
  QVERIFY(!dock.select_preset("no-such-preset"));
}

void TestSweepDock::spec_errors_name_the_key() {
  SweepDock dock([] { return short_base(); });
  dock.set_spec_document(spec_doc(json::array({axis("gains.hosm_rho", 0.2, 0.8, 0)})));
  QVERIFY(!dock.run());
  QVERIFY2(dock.messageLabel()->text().contains("axes[0].count"), qPrintable(dock.messageLabel()->text()));
  QVERIFY(!dock.runner().running());
}

void TestSweepDock::one_axis_fills_the_line_plot_with_the_cli_numbers() {
  const json doc = spec_doc(json::array({axis("gains.hosm_rho", 0.2, 0.8, 4)}), json::array({"hosm", "sgn"}));
  SweepDock dock([] { return short_base(); });
  dock.set_spec_document(doc);
  dock.set_jobs(2);
  QVERIFY(dock.run());
  QTRY_VERIFY_WITH_TIMEOUT(!dock.runner().running(), 30000);
  const auto spec = spec_of(doc);
  QCOMPARE(dock.runner().rows().size(), spec.point_count());
  QCOMPARE(dock.plots()->mode(), SweepPlots::Mode::line);
  // Each mark is the axis value and the metric of model::run_point for that point.
  const std::size_t m = 4;  // max |i*_qse|
  dock.metricBox()->setCurrentIndex(static_cast<int>(m));
  QCOMPARE(dock.plots()->marks().size(), spec.point_count());
  for (const auto& mark : dock.plots()->marks()) {
    const auto r = smc::model::run_point(spec, mark.k);
    QCOMPARE(mark.x, smc::model::sweep_point(spec, mark.k).values[0]);
    QCOMPARE(mark.y, metric(r.report.metrics, m));
  }
  // Save results: the bytes smc-sim sweep writes for the same spec.
  QTemporaryDir dir;
  const QString saved = dir.filePath("saved.csv");
  QCOMPARE(dock.save_results(saved), QString());
  smc::model::SweepOptions o;
  o.out_dir = dir.filePath("cli").toStdString();
  o.jobs = 1;
  const auto sum = smc::model::run_sweep(spec, o);
  QVERIFY2(sum.error.empty(), sum.error.c_str());
  QCOMPARE(read_all(saved), read_all(dir.filePath("cli/results.csv")));
}

void TestSweepDock::two_axes_fill_the_heat_map() {
  const json doc =
      spec_doc(json::array({axis("gains.hosm_rho", 0.2, 0.8, 3), axis("gains.hosm_W", 4, 12, 2)}));
  SweepDock dock([] { return short_base(); });
  dock.set_spec_document(doc);
  QVERIFY(dock.run());
  QTRY_VERIFY_WITH_TIMEOUT(!dock.runner().running(), 30000);
  QCOMPARE(dock.plots()->mode(), SweepPlots::Mode::heat_map);
  auto* map = qobject_cast<QCPColorMap*>(dock.plots()->plot()->plottable(0));
  QVERIFY(map);
  QCOMPARE(map->data()->keySize(), 3);
  QCOMPARE(map->data()->valueSize(), 2);
  QVERIFY(map->colorScale());
  const auto spec = spec_of(doc);
  for (std::size_t k = 0; k < spec.point_count(); ++k) {
    const auto p = smc::model::sweep_point(spec, k);
    const auto r = smc::model::run_point(spec, k);
    // The last grid axis varies fastest: grid index = i_rho * 2 + i_W.
    QCOMPARE(map->data()->cell(static_cast<int>(p.grid_index / 2), static_cast<int>(p.grid_index % 2)),
             r.report.metrics.theta_err_max_rad);
  }
}

void TestSweepDock::monte_carlo_draws_boxes() {
  json a{{"key", "plant.J_kg_m2"}, {"kind", "uniform"}, {"min", 0.8}, {"max", 1.2}, {"relative", true}};
  json doc = spec_doc(json::array({a}), json::array({"hosm", "sgn"}));
  doc["points"] = 6;
  SweepDock dock([] { return short_base(); });
  dock.set_spec_document(doc);
  QVERIFY(dock.run());
  QTRY_VERIFY_WITH_TIMEOUT(!dock.runner().running(), 30000);
  QCOMPARE(dock.plots()->mode(), SweepPlots::Mode::boxes);
  QCPStatisticalBox* box = nullptr;
  for (int i = 0; i < dock.plots()->plot()->plottableCount(); ++i)
    if (auto* b = qobject_cast<QCPStatisticalBox*>(dock.plots()->plot()->plottable(i))) box = b;
  QVERIFY(box);
  QCOMPARE(box->data()->size(), 2);  // one per controller
  // Each box's median is the median of its controller's six runs.
  const auto spec = spec_of(doc);
  for (std::size_t c = 0; c < 2; ++c) {
    std::vector<double> v;
    for (std::size_t k = c; k < spec.point_count(); k += 2)
      v.push_back(smc::model::run_point(spec, k).report.metrics.theta_err_max_rad);
    std::sort(v.begin(), v.end());
    QCOMPARE(box->data()->at(static_cast<int>(c))->median, 0.5 * (v[2] + v[3]));
  }
}

void TestSweepDock::cancel_stops_while_the_ui_runs() {
  // 4000 points of the 2 s paper run: seconds of work, cancelled early.
  json doc = spec_doc(json::array({axis("gains.hosm_rho", 0.1, 1.0, 40), axis("gains.hosm_W", 2, 32, 100)}));
  doc["base"] = "paper";
  SweepDock dock([] { return short_base(); });
  dock.set_spec_document(doc);
  dock.set_jobs(2);
  int ticks = 0;
  QTimer timer;
  timer.setInterval(5);
  QObject::connect(&timer, &QTimer::timeout, [&] { ++ticks; });
  timer.start();
  QVERIFY(dock.run());
  QVERIFY(dock.runner().running());  // run() returned at once: the points run elsewhere
  QVERIFY(dock.cancelButton()->isEnabled());
  QTRY_VERIFY_WITH_TIMEOUT(!dock.runner().rows().empty(), 30000);
  const int ticks_while_running = ticks;
  QVERIFY(dock.runner().running());
  QVERIFY(ticks_while_running > 0);  // the event loop ran while the sweep did
  dock.cancel();
  QTRY_VERIFY_WITH_TIMEOUT(!dock.runner().running(), 30000);
  const auto& rows = dock.runner().rows();
  QVERIFY(rows.size() < dock.runner().total());
  for (std::size_t k = 0; k < rows.size(); ++k) QCOMPARE(rows[k].point.index, k);  // a prefix, no gap
  QVERIFY2(dock.messageLabel()->text().startsWith("cancelled"), qPrintable(dock.messageLabel()->text()));
  // What was done can be saved: the header and one line per row.
  QTemporaryDir dir;
  QCOMPARE(dock.save_results(dir.filePath("r.csv")), QString());
  QCOMPARE(read_all(dir.filePath("r.csv")).count('\n'), static_cast<qsizetype>(rows.size() + 1));
}

void TestSweepDock::clicking_a_point_adds_its_run() {
  smc::ui::MainWindow w(false);
  w.set_quiet(true);
  auto* sweep_dock = w.findChild<QDockWidget*>("sweepDock");
  QVERIFY(sweep_dock);
  auto* dock = w.findChild<SweepDock*>();
  QVERIFY(dock);
  w.show();
  sweep_dock->show();
  sweep_dock->raise();
  const json doc = spec_doc(json::array({axis("gains.hosm_rho", 0.2, 0.8, 3)}));
  dock->set_spec_document(doc);
  QVERIFY(dock->run());
  QTRY_VERIFY_WITH_TIMEOUT(!dock->runner().running(), 30000);
  const std::size_t runs_before = w.runs()->runs().size();
  const QPointF p = dock->plots()->pixel_of(1);
  QVERIFY(p.x() >= 0);
  QTest::mouseClick(dock->plots()->plot(), Qt::LeftButton, {}, p.toPoint());
  QTRY_VERIFY_WITH_TIMEOUT(w.runs()->runs().size() == runs_before + 1 && w.runs()->runs().back()->complete,
                           30000);
  const auto& run = *w.runs()->runs().back();
  QVERIFY2(run.name.contains("#1"), qPrintable(run.name));
  QVERIFY(!run.samples.empty());  // re-simulated with samples, in the main plots
  const auto& row = *dock->runner().row(1);
  for (std::size_t i = 0; i < std::size(smc::model::kMetricFields); ++i) {
    const double a = metric(run.metrics, i), b = metric(row.result.report.metrics, i);
    QVERIFY2((std::isnan(a) && std::isnan(b)) || std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)),
             smc::model::kMetricFields[i].key);  // NaN: a metric that does not apply (step metrics)
  }
}

QTEST_MAIN(TestSweepDock)
#include "test_sweep_dock.moc"
