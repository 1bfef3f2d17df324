// The Identify dock (issue 11 section 4), headless: the tests run in the simulator on a hidden,
// perturbed machine and the fit on the dock's worker thread; the estimates table recovers the
// machine; Accept puts it into the editor (undoable), "Tune on this model" gives the Tune dock the
// identified base; a folder of recordings is fitted the same way; bad folders, refused keys and
// Cancel give clear messages.
#include <qcustomplot.h>
#include <QDockWidget>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "identify/identify.h"
#include "model/runner.h"
#include "model/scenario_io.h"
#include "model/sinks.h"
#include "ui/ident_dock.h"
#include "ui/main_window.h"
#include "ui/param_form.h"
#include "ui/scenario_panel.h"
#include "ui/tune_dock.h"

using smc::control::IdentTest;
using smc::ui::IdentDock;
using smc::ui::IdentRunner;

namespace {

// The hidden machine: the paper's with Rs +10 %, Rr +30 %, Lm -15 %, J x2.
struct Truth {
  const char* key;
  double factor;
};
constexpr Truth kMachine[] = {
    {"plant.R_s_Ohm", 1.1}, {"plant.R_r_Ohm", 1.3}, {"plant.L_m_H", 0.85}, {"plant.J_kg_m2", 2.0}};

double value_of(const smc::model::Scenario& s, const std::string& path) {
  const auto key = smc::model::resolve_scenario_key(path);
  return smc::model::get_scenario_value(s, std::get<smc::model::ScenarioKey>(key));
}

QStringList machine_sets(const smc::model::Scenario& told) {
  QStringList out;
  for (const auto& t : kMachine)
    out << QString("%1=%2").arg(t.key).arg(value_of(told, t.key) * t.factor, 0, 'g', 17);
  return out;
}

// Short tests: about a second of simulated time in all.
void shorten(IdentDock& dock) {
  for (const auto& [key, text] : {std::pair{"dc_step_s", "0.1"}, std::pair{"ac_cycles", "2"},
                                  std::pair{"cd_accel_s", "0.15"}, std::pair{"cd_coast_s", "0.1"}}) {
    auto* f = dock.testForm()->field(key);
    QVERIFY2(f, key);
    f->setText(text);
  }
  QCOMPARE(static_cast<double>(dock.test_params().dc_step_s), 0.1);
}

// The Estimate column of `key`'s row (NaN if absent).
double estimate(const QTableWidget* t, const QString& key) {
  for (int r = 0; r < t->rowCount(); ++r)
    if (t->item(r, 0)->text() == key) return t->item(r, 2)->text().split(' ').front().toDouble();
  return std::nan("");
}

bool diff_lists(const QTableWidget* t, const QString& key) {
  for (int r = 0; r < t->rowCount(); ++r)
    if (t->item(r, 0)->text() == key) return true;
  return false;
}

// A test's recording as `smc-sim identify --run-tests` writes it: DIR/<test>/samples.csv + run.json.
void write_test_folder(const std::filesystem::path& dir, const smc::model::Scenario& told, IdentTest test,
                       const smc::model::Scenario& machine) {
  const auto s = smc::identify::ident_test_scenario(told, test);
  const auto sub = dir / smc::control::kIdentTestNames.names[static_cast<int>(test)];
  std::filesystem::create_directories(sub);
  const auto report = [&] {
    smc::model::CsvSink csv((sub / "samples.csv").string());
    return smc::model::run_scenario(smc::identify::on_machine(s, machine), &csv);
  }();
  std::ofstream(sub / "run.json") << smc::model::run_report_json(s, report, "test");
}

}  // namespace

// A stand-in for a target (the seam hardware/ident_session plugs into): it reports the start of the
// first test and some of its samples, then holds until released, then runs the tests in the simulator.
class HeldSource : public smc::ui::IdentSource {
 public:
  explicit HeldSource(const std::atomic<bool>& release) : release_(release) {}
  std::string acquire(const smc::ui::IdentRequest& request, smc::ui::IdentSink& sink) override {
    sink.test_started(0, 0.5);
    std::vector<smc::model::Sample> samples(10);
    for (std::size_t i = 0; i < samples.size(); ++i) samples[i].t_s = 0.01 * static_cast<double>(i);
    sink.test_samples(0, samples);
    while (!release_ && !sink.stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    return smc::ui::SimulatorIdentSource().acquire(request, sink);
  }

 private:
  const std::atomic<bool>& release_;
};

class TestIdentDock : public QObject {
  Q_OBJECT
 private slots:
  void recovers_a_hidden_machine_and_accepts_it();
  void fits_a_folder_of_recordings();
  void a_bad_folder_gives_a_clear_message();
  void refusals_and_cancel();
  void a_target_source_reports_live();
};

void TestIdentDock::recovers_a_hidden_machine_and_accepts_it() {
  smc::ui::MainWindow w(false);
  w.set_quiet(true);
  w.show();
  auto* dock = w.findChild<IdentDock*>();
  QVERIFY(dock);
  auto* dock_widget = w.findChild<QDockWidget*>("identDock");
  QVERIFY(dock_widget);
  const smc::model::Scenario told = w.scenarioPanel()->scenario();
  dock->set_source(IdentDock::SourceKind::simulator);
  dock->set_hidden_machine(machine_sets(told));
  dock->set_tests({IdentTest::dc, IdentTest::ac, IdentTest::coast});
  // The coast test turns the shaft: the default keys then include the friction, as the CLI's.
  QVERIFY(dock->fit_keys().contains("plant.F_c_N_m"));
  shorten(*dock);
  dock->set_fit_keys({"plant.R_s_Ohm", "plant.L_ls_H", "plant.L_m_H", "plant.R_r_Ohm", "plant.J_kg_m2"});

  QVERIFY(dock->run());
  QVERIFY(dock->runner().running());  // run() returned at once
  QVERIFY(!dock->findChild<QPushButton*>("identRun")->isEnabled());
  QTRY_VERIFY_WITH_TIMEOUT(!dock->runner().running(), 60000);
  QVERIFY2(dock->runner().result().has_value(), qPrintable(dock->messageLabel()->text()));
  QVERIFY(dock->runner().status().fit_iterations > 0);  // the fit's iterations were reported

  // The estimates table recovers the hidden machine (ideal sensors: to far better than 1 %).
  const auto* table = dock->estimatesTable();
  QCOMPARE(table->rowCount(), 5);
  for (const auto& t : kMachine) {
    const double truth = value_of(told, t.key) * t.factor;
    const double got = estimate(table, t.key);
    QVERIFY2(std::abs(got - truth) <= 1e-3 * truth,
             qPrintable(QString("%1: %2 for %3").arg(t.key).arg(got).arg(truth)));
  }
  QVERIFY2(table->item(0, 2)->toolTip().contains("correlation with plant.L_ls_H"),
           qPrintable(table->item(0, 2)->toolTip()));
  // Each test's plot: measured, the identified model's replay, and the residual.
  const auto& traces = dock->runner().traces();
  QCOMPARE(traces.size(), std::size_t{3});
  for (int k = 0; k < 3; ++k) {
    dock->show_trace(k, "v_dse");
    QVERIFY(dock->plot()->graph(0)->dataCount() > 100);
    QCOMPARE(dock->plot()->graph(1)->dataCount(), dock->plot()->graph(0)->dataCount());
    QCOMPARE(dock->plot()->graph(2)->dataCount(), dock->plot()->graph(0)->dataCount());
  }
  QVERIFY2(dock->residualLabel()->text().contains("v_dse"), qPrintable(dock->residualLabel()->text()));

  // The diff: the plant keys and the drive's estimates that change.
  for (const char* key : {"plant.R_r_Ohm", "plant.L_m_H", "plant.J_kg_m2", "drive.est_R_r_Ohm"})
    QVERIFY2(diff_lists(dock->diffTable(), key), key);

  // Accept: the editor takes the identified plant and estimates; Edit > Undo brings the old back.
  QCOMPARE(dock->accept(), QString());
  const auto accepted = w.scenarioPanel()->scenario();
  const double rr = value_of(told, "plant.R_r_Ohm") * 1.3;
  QVERIFY(std::abs(accepted.plant.R_r_Ohm - rr) <= 1e-3 * rr);
  // The drive's estimates follow the identified plant (the slip gain's R_r plus the referred RrEXT).
  auto following = accepted;
  following.sim.estimates_follow_plant = 1.0;
  QCOMPARE(smc::model::effective_drive(accepted).est_R_r_Ohm,
           smc::model::effective_drive(following).est_R_r_Ohm);
  QVERIFY(smc::model::effective_drive(accepted).est_R_r_Ohm != smc::model::effective_drive(told).est_R_r_Ohm);
  QCOMPARE(accepted.controller, told.controller);  // only the plant and the drive changed
  QCOMPARE(dock->diffTable()->rowCount(), 0);      // the editor now holds it
  w.undoStack()->undo();
  QCOMPARE(w.scenarioPanel()->scenario().plant.R_r_Ohm, told.plant.R_r_Ohm);
  QVERIFY(dock->diffTable()->rowCount() > 0);

  // Tune on this model: the Tune dock opens with the identified scenario as its base.
  auto* tune = w.findChild<smc::ui::TuneDock*>();
  QVERIFY(tune);
  QVERIFY(tune->select_preset("hosm-paper"));
  QCOMPARE(dock->tune_on_model(), QString());
  QVERIFY(tune->has_base_scenario());
  QVERIFY(!w.findChild<QDockWidget*>("tuneDock")->isHidden());
  const auto spec = tune->build_spec();
  const auto* e = std::get_if<std::string>(&spec);
  QVERIFY2(!e, e ? e->c_str() : "");
  QVERIFY(std::abs(std::get<smc::model::TuneSpec>(spec).base.plant.R_r_Ohm - rr) <= 1e-3 * rr);
}

void TestIdentDock::fits_a_folder_of_recordings() {
  QTemporaryDir tmp;
  smc::ui::ScenarioPanel panel;
  IdentDock dock(&panel);
  shorten(dock);
  smc::model::Scenario told = panel.scenario();
  told.ident = dock.test_params();
  smc::model::Scenario machine = told;
  for (const QString& kv : machine_sets(told))
    QVERIFY(!smc::model::apply_scenario_override(machine, kv.toStdString()));
  for (const auto t : {IdentTest::dc, IdentTest::ac})
    write_test_folder(tmp.path().toStdString(), told, t, machine);
  dock.set_source(IdentDock::SourceKind::folder);
  dock.set_folder(tmp.path());
  dock.set_tests({IdentTest::dc, IdentTest::ac});
  dock.set_fit_keys({"plant.R_s_Ohm", "plant.L_ls_H", "plant.L_m_H", "plant.R_r_Ohm"});
  QVERIFY(dock.run());
  QTRY_VERIFY_WITH_TIMEOUT(!dock.runner().running(), 60000);
  QVERIFY2(dock.runner().result().has_value(), qPrintable(dock.messageLabel()->text()));
  for (const auto& t : kMachine) {
    if (std::string_view(t.key) == "plant.J_kg_m2") continue;
    const double truth = value_of(told, t.key) * t.factor;
    QVERIFY(std::abs(estimate(dock.estimatesTable(), t.key) - truth) <= 1e-3 * truth);
  }
  // The recordings as loaded are the traces.
  QCOMPARE(dock.runner().traces().size(), std::size_t{2});
  QVERIFY(dock.runner().traces()[0].complete);
}

void TestIdentDock::a_bad_folder_gives_a_clear_message() {
  QTemporaryDir tmp;
  smc::ui::ScenarioPanel panel;
  IdentDock dock(&panel);
  dock.set_source(IdentDock::SourceKind::folder);
  dock.set_tests({IdentTest::dc});
  auto run_to_end = [&] {
    QVERIFY(dock.run());
    QTRY_VERIFY_WITH_TIMEOUT(!dock.runner().running(), 30000);
    QVERIFY(!dock.runner().result());
  };
  // Not a folder.
  const QString nowhere = tmp.path() + "/nowhere";
  dock.set_folder(nowhere);
  run_to_end();
  QVERIFY2(dock.messageLabel()->text().contains(nowhere + "' is not a folder"),
           qPrintable(dock.messageLabel()->text()));
  QVERIFY(dock.messageLabel()->text().contains("dc, ac, no_load, coast"));
  // A folder without the test's folder.
  dock.set_folder(tmp.path());
  run_to_end();
  QVERIFY2(dock.messageLabel()->text().contains("/dc' is missing"), qPrintable(dock.messageLabel()->text()));
  // A test folder whose recording is not one.
  std::filesystem::create_directories(tmp.path().toStdString() + "/dc");
  std::ofstream(tmp.path().toStdString() + "/dc/samples.csv") << "a,b\n1,2\n";
  std::ofstream(tmp.path().toStdString() + "/dc/run.json") << "{}";
  run_to_end();
  QVERIFY2(dock.messageLabel()->text().contains("samples.csv") &&
               dock.messageLabel()->text().contains("no column \"t [s]\""),
           qPrintable(dock.messageLabel()->text()));
  // A recording of another test (a normal run's scenario in dc/).
  std::ofstream(tmp.path().toStdString() + "/dc/run.json")
      << "{\"scenario\": " << smc::model::scenario_to_json(panel.scenario()) << "}";
  {
    smc::model::Scenario s = panel.scenario();
    s.sim.duration_s = 0.05;
    smc::model::CsvSink csv(tmp.path().toStdString() + "/dc/samples.csv");
    smc::model::run_scenario(s, &csv);
  }
  run_to_end();
  QVERIFY2(dock.messageLabel()->text().contains("a normal run (ident.test = none), not the dc test"),
           qPrintable(dock.messageLabel()->text()));
}

void TestIdentDock::refusals_and_cancel() {
  smc::ui::ScenarioPanel panel;
  IdentDock dock(&panel);
  // The keys the fit refuses are listed, disabled, with the CLI's reason.
  const auto items = dock.fitList()->findItems("plant.L_lr_H", Qt::MatchStartsWith);
  QCOMPARE(items.size(), 1);
  QVERIFY(!(items.front()->flags() & Qt::ItemIsEnabled));
  QVERIFY2(items.front()->toolTip().contains("not identifiable from terminal data"),
           qPrintable(items.front()->toolTip()));
  // J from standstill tests alone: the fit's refusal, after the test ran.
  shorten(dock);
  dock.set_tests({IdentTest::dc});
  dock.set_fit_keys({"plant.R_s_Ohm", "plant.J_kg_m2"});
  QVERIFY(dock.run());
  QTRY_VERIFY_WITH_TIMEOUT(!dock.runner().running(), 30000);
  QVERIFY2(dock.messageLabel()->text().contains("speed never left zero") &&
               dock.messageLabel()->text().contains("plant.J_kg_m2 is not identifiable"),
           qPrintable(dock.messageLabel()->text()));
  // A bad hidden machine is named.
  dock.set_hidden_machine({"plant.R_r_Ohm=-1"});
  QVERIFY(dock.run());
  QTRY_VERIFY_WITH_TIMEOUT(!dock.runner().running(), 30000);
  QVERIFY2(dock.messageLabel()->text().startsWith("hidden machine: ") &&
               dock.messageLabel()->text().contains("R_r_Ohm"),
           qPrintable(dock.messageLabel()->text()));
  // Cancel: the run ends, says so, and gives no estimates.
  dock.set_hidden_machine({});
  dock.set_tests({IdentTest::dc, IdentTest::ac, IdentTest::no_load, IdentTest::coast});
  QVERIFY(dock.run());
  dock.cancel();
  QTRY_VERIFY_WITH_TIMEOUT(!dock.runner().running(), 30000);
  QVERIFY(dock.runner().cancelled());
  QCOMPARE(dock.messageLabel()->text(), QString("cancelled"));
  QCOMPARE(dock.estimatesTable()->rowCount(), 0);
  QVERIFY(!dock.findChild<QPushButton*>("identAccept")->isEnabled());
  // The fit's own progress and cancel (what the dock's Cancel does once the tests are done).
  {
    auto s = smc::identify::ident_test_scenario(panel.scenario(), IdentTest::dc);
    smc::model::RecorderSink rec;
    smc::model::run_scenario(s, &rec);
    smc::model::Scenario start = s;
    start.plant.R_r_Ohm *= 1.2;  // something to fit
    const std::vector runs{smc::identify::recorded_run_from_samples("dc", start, rec.samples)};
    smc::identify::IdentifyOptions o;
    o.fit = {"plant.R_r_Ohm"};
    int calls = 0;
    o.progress = [&](const smc::identify::FitProgress& p) {
      ++calls;
      return p.iteration < 1;
    };
    const auto r = smc::identify::identify_plant(runs, start.plant, o);
    QVERIFY(std::holds_alternative<std::string>(r));
    QCOMPARE(std::get<std::string>(r), std::string(smc::identify::kFitCancelled));
    QCOMPARE(calls, 2);  // iteration 0 (the start) and 1
  }
  // Nothing chosen: refused before anything runs.
  dock.set_tests({});
  QVERIFY(!dock.run());
  QCOMPARE(dock.messageLabel()->text(), QString("choose at least one test"));
}

void TestIdentDock::a_target_source_reports_live() {
  smc::ui::ScenarioPanel panel;
  IdentDock dock(&panel);
  shorten(dock);
  dock.set_tests({IdentTest::dc});
  dock.set_fit_keys({"plant.R_s_Ohm", "plant.L_ls_H", "plant.L_m_H", "plant.R_r_Ohm"});
  // Without a target source the choice is refused with the factory's reason.
  std::atomic<bool> release{false};
  bool connected = false;
  dock.set_target_source(
      [&](QString& why) -> std::shared_ptr<smc::ui::IdentSource> {
        if (!connected) {
          why = "connect a target first";
          return nullptr;
        }
        return std::make_shared<HeldSource>(release);
      },
      "the connected target");
  dock.set_source(IdentDock::SourceKind::target);
  QCOMPARE(dock.source(), IdentDock::SourceKind::target);
  QVERIFY(!dock.run());
  QCOMPARE(dock.messageLabel()->text(), QString("connect a target first"));
  connected = true;
  QVERIFY(dock.run());
  // The first samples are plotted while the test is under way.
  QTRY_VERIFY_WITH_TIMEOUT(dock.runner().traces().at(0).t_s.size() == 10, 10000);
  QVERIFY(!dock.runner().traces()[0].complete);
  QCOMPARE(dock.runner().status().phase, IdentRunner::Phase::acquiring);
  QVERIFY2(dock.statusLabel()->text().startsWith("test 1 of 1 (dc): 0.09 of 0.5 s"),
           qPrintable(dock.statusLabel()->text()));
  QCOMPARE(dock.plot()->graph(0)->dataCount(), 10);
  release = true;
  QTRY_VERIFY_WITH_TIMEOUT(!dock.runner().running(), 60000);
  QVERIFY2(dock.runner().result().has_value(), qPrintable(dock.messageLabel()->text()));
  QCOMPARE(dock.estimatesTable()->rowCount(), 4);
  QVERIFY(dock.runner().traces()[0].complete);
}

QTEST_MAIN(TestIdentDock)
#include "test_ident_dock.moc"
