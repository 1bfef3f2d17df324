// The Tune panel (issue 12 section 4), headless: a short tuning from the panel runs on worker threads,
// draws its best cost against evaluations, and "Apply to the gain editor" puts the best gains (and the
// spec's controller) into the scenario editor.
#include <qcustomplot.h>
#include <QComboBox>
#include <QLabel>
#include <QLineEdit>
#include <QTest>
#include <cmath>
#include <nlohmann/json.hpp>

#include "ui/param_form.h"
#include "ui/scenario_panel.h"
#include "ui/tune_dock.h"

using nlohmann::json;
using smc::ui::TuneDock;

class TestTuneDock : public QObject {
  Q_OBJECT
 private slots:
  void the_preset_is_listed();
  void a_short_tuning_applies_its_gains();
};

void TestTuneDock::the_preset_is_listed() {
  smc::ui::ScenarioPanel panel;
  TuneDock dock(&panel);
  QVERIFY(dock.select_preset("hosm-paper"));
  const auto spec = dock.build_spec();
  const auto* error = std::get_if<std::string>(&spec);
  QVERIFY2(!error, error ? error->c_str() : "");
  QCOMPARE(std::get<smc::model::TuneSpec>(spec).gains.size(), std::size_t{4});
}

void TestTuneDock::a_short_tuning_applies_its_gains() {
  // Two HOSM gains on 0.2 s runs, 24 evaluations, no polish: a second or two.
  const json doc = {{"format", "smc-workbench-tune"},
                    {"version", 1},
                    {"scenario", "paper"},
                    {"set", {"sim.duration_s=0.2"}},
                    {"controller", "hosm"},
                    {"gains",
                     {{{"key", "hosm_W"}, {"min", 1}, {"max", 50}, {"scale", "log"}},
                      {{"key", "hosm_lambda"}, {"min", 0.01}, {"max", 5}, {"scale", "log"}}}},
                    {"cost", {{"terms", {{{"metric", "theta_err_rms_rad"}, {"weight", 100}}}}}},
                    {"optimizer", {{"max_evaluations", 24}, {"polish_evaluations", 0}}},
                    {"seed", 3}};
  smc::ui::ScenarioPanel panel;
  auto s = panel.scenario();
  s.controller = smc::control::ControllerKind::sgn;
  panel.setScenario(s);
  TuneDock dock(&panel);
  dock.set_spec_document(doc);
  dock.set_jobs(2);
  QCOMPARE(dock.apply_best(), QString("no tuned gains yet"));
  QVERIFY(dock.run());
  QVERIFY(dock.runner().running());  // run() returned at once
  QTRY_VERIFY_WITH_TIMEOUT(!dock.runner().running(), 60000);
  const auto& r = dock.runner().result();
  QVERIFY(r.has_value());
  QCOMPARE(r->best_gains.size(), std::size_t{2});
  // The live curve: one point per generation, ending at the result's best cost.
  const auto* g = dock.plot()->graph(0);
  QCOMPARE(g->dataCount(), static_cast<int>(dock.runner().progress().size()));
  QVERIFY(g->dataCount() > 0);
  QCOMPARE((g->data()->constEnd() - 1)->value, r->best_cost);
  QCOMPARE(dock.runner().progress().back().best_gains, r->best_gains);
  QVERIFY2(dock.bestLabel()->text().contains("hosm_W"), qPrintable(dock.bestLabel()->text()));

  QCOMPARE(dock.apply_best(), QString());
  const auto applied = panel.scenario();
  QCOMPARE(applied.controller, smc::control::ControllerKind::hosm);
  QCOMPARE(applied.gains.hosm_W, r->best_gains[0]);
  QCOMPARE(applied.gains.hosm_lambda, r->best_gains[1]);
  // The editor shows them.
  auto* w_field = panel.gainEditor()->field("hosm_W");
  QVERIFY(w_field);
  QVERIFY(std::abs(w_field->text().toDouble() - r->best_gains[0]) <= 1e-4 * r->best_gains[0]);
}

QTEST_MAIN(TestTuneDock)
#include "test_tune_dock.moc"
