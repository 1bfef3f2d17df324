// Gain tuning (model/tune_spec.h, model/tune.h): every refusal of a spec names its key; the box mapping;
// the cost of a run (terms, current cap, failures); a small real tuning improves on its start and gives
// the same evaluations with one or two jobs; the preset loads; the schema lists the tables.
#include <QTest>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <variant>

#include "model/metrics.h"
#include "model/sweep.h"
#include "model/tune.h"
#include "model/worker_pool.h"

using namespace smc;
using namespace smc::model;
using nlohmann::json;

namespace {

// Two HOSM gains on a short paper run: a tuning in well under a second.
json small_spec() {
  return json::parse(R"({
    "format": "smc-workbench-tune", "version": 1, "scenario": "paper", "set": ["sim.duration_s=0.4"],
    "gains": [{"key": "hosm_W", "min": 1, "max": 100, "scale": "log"},
              {"key": "hosm_lambda", "min": 0.01, "max": 10, "scale": "log"}],
    "cost": {"terms": [{"metric": "theta_err_max_rad", "weight": 50},
                       {"metric": "chattering_tv_A_per_s", "weight": 0.01}],
             "current_cap_A": 6},
    "optimizer": {"max_evaluations": 36, "polish_evaluations": 8}
  })");
}

TuneSpec parse(const json& doc) {
  auto r = tune_spec_from_json(doc.dump(), "");
  if (auto* e = std::get_if<std::string>(&r)) qFatal("spec refused: %s", e->c_str());
  return std::get<TuneSpec>(std::move(r));
}

}  // namespace

class TestTune : public QObject {
  Q_OBJECT
 private slots:
  void spec_reads() {
    const auto s = parse(small_spec());
    QCOMPARE(s.gains.size(), std::size_t{2});
    QCOMPARE(std::string(s.gains[0].key()), std::string("hosm_W"));
    QVERIFY(s.gains[0].log);
    QCOMPARE(s.gains[0].start, 8.0);  // the scenario's value (the paper's W)
    QCOMPARE(s.base.sim.duration_s, 0.4);
    QCOMPARE(s.cost.current_cap_A, 6.0);
    QCOMPARE(s.cost.failure_cost, 100.0);  // the table's default
    QCOMPARE(s.optimizer.max_evaluations, 36.0);
    QCOMPARE(s.terms.size(), std::size_t{2});
  }

  void errors_name_the_key_data() {
    QTest::addColumn<QString>("pointer");  // JSON pointer to change ("" : remove nothing, add "extra")
    QTest::addColumn<QString>("value");    // its new value as JSON; "DELETE" removes it
    QTest::addColumn<QString>("expected");
    const auto row = [](const char* name, const char* ptr, const char* val, const char* exp) {
      QTest::newRow(name) << ptr << val << exp;
    };
    row("format", "/format", "\"smc-workbench-scenario\"", "\"format\" must be");
    row("newer version", "/version", "2", "newer than this program");
    row("unknown top key", "/foo", "1", "unknown key foo");
    row("scenario type", "/scenario", "5", "scenario must be");
    row("scenario file", "/scenario", "\"no-such-file.json\"", "scenario: cannot open");
    row("set", "/set/0", "\"gains.hosm_W=-1\"", "set[0]: gains.hosm_W");
    row("controller", "/controller", "\"pid\"", "controller must be one of");
    row("gain of another controller", "/gains/1/key", "\"sgn_k_A\"",
        "gains[1].key must be a continuous gain");
    row("gain min out of range", "/gains/0/min", "0", "gains[0].min: hosm_W");
    row("min above max", "/gains/0/min", "200", "gains[0] (hosm_W): min must be below max");
    row("scale", "/gains/0/scale", "\"cubic\"", "gains[0].scale must be");
    row("start outside", "/gains/0/start", "1000", "gains[0].start must lie in");
    row("gain extra key", "/gains/0/step", "1", "unknown key gains[0].step");
    row("gain twice", "/gains/1/key", "\"hosm_W\"", "gains[1].key: hosm_W is listed twice");
    row("no gains", "/gains", "[]", "gains must be a non-empty array");
    row("metric", "/cost/terms/0/metric", "\"speed\"", "cost.terms[0].metric must be one of");
    row("weight", "/cost/terms/1/weight", "-1", "cost.terms[1].weight must be");
    row("cost option", "/cost/current_cap_A", "-1", "cost.current_cap_A");
    row("cost unknown", "/cost/cap", "1", "unknown key cost.cap");
    row("optimizer option", "/optimizer/sigma0", "0", "optimizer.sigma0");
    row("optimizer integer", "/optimizer/max_evaluations", "10.5", "optimizer.max_evaluations");
    row("optimizer unknown", "/optimizer/lambda", "8", "unknown key optimizer.lambda");
    row("robust aggregate", "/robust/aggregate", "\"median\"", "robust.aggregate: unknown value 'median'");
    row("seed", "/seed", "-3", "seed must be a whole number");
    row("cost missing", "/cost", "DELETE", "\"cost\" is missing");
  }
  void errors_name_the_key() {
    QFETCH(QString, pointer);
    QFETCH(QString, value);
    QFETCH(QString, expected);
    json doc = small_spec();
    const json::json_pointer ptr(pointer.toStdString());
    if (value == "DELETE")
      doc.erase(ptr.back());
    else
      doc[ptr] = json::parse(value.toStdString());
    auto r = tune_spec_from_json(doc.dump(), "");
    QVERIFY2(std::holds_alternative<std::string>(r), "the spec was accepted");
    const auto& e = std::get<std::string>(r);
    QVERIFY2(e.find(expected.toStdString()) != std::string::npos, e.c_str());
  }

  void malformed_json_is_refused() {
    auto r = tune_spec_from_json("{\"format\": \"smc-workbench-tune\", \"version\": 1,", "");
    QVERIFY(std::holds_alternative<std::string>(r));
    r = tune_spec_from_json("{\"format\": 1, \"format\": 2}", "");
    QVERIFY(std::get<std::string>(r).find("duplicate key") != std::string::npos);
  }

  void box_mapping() {
    TuneGain lin{0, 2.0, 6.0, false, 3.0}, lg{0, 0.01, 100.0, true, 1.0};
    QCOMPARE(gain_at(lin, 0.0), 2.0);
    QCOMPARE(gain_at(lin, 1.0), 6.0);
    QCOMPARE(gain_at(lin, 0.25), 3.0);
    QCOMPARE(gain_at(lg, 0.0), 0.01);
    QCOMPARE(gain_at(lg, 1.0), 100.0);
    QVERIFY(std::abs(gain_at(lg, 0.5) - 1.0) < 1e-12);  // log: the geometric middle
    for (double v : {0.02, 0.5, 7.0, 99.0})
      QVERIFY(std::abs(gain_at(lg, gain_coordinate(lg, v)) / v - 1) < 1e-12);
    QCOMPARE(gain_coordinate(lin, 100.0), 1.0);  // clipped into the box
  }

  void run_cost_terms_cap_and_failures() {
    const auto spec = parse(small_spec());
    const Scenario s = spec.base;
    RunReport r;
    r.outcome.end = RunOutcome::End::completed;
    r.simulated_s = s.sim.duration_s;
    r.metrics.theta_err_max_rad = 0.02;
    r.metrics.chattering_tv_A_per_s = 100;
    r.metrics.i_qse_ref_max_A = 3;
    const double tracked = run_cost(spec, s, r);
    QCOMPARE(tracked, 50 * 0.02 + 0.01 * 100);
    r.metrics.i_qse_ref_max_A = 7.5;  // 1.5 A over the 6 A cap, 10 per ampere
    QVERIFY(std::abs(run_cost(spec, s, r) - (tracked + 15)) < 1e-12);
    r.metrics.i_qse_ref_max_A = 3;
    r.verdict = "tracking lost: ...";
    QCOMPARE(run_cost(spec, s, r), tracked + 100);
    // Diverged: 2 to 3 failure costs, more for an earlier end, whatever the metrics say.
    r.outcome.end = RunOutcome::End::diverged;
    r.outcome.fault = SimFault{};
    r.simulated_s = 0.3;
    const double late = run_cost(spec, s, r);
    r.simulated_s = 0.1;
    const double early = run_cost(spec, s, r);
    QVERIFY(late > 200 && late < 300);
    QVERIFY(early > late && early <= 300);
  }

  void small_tuning_improves_and_ignores_jobs() {
    const auto spec = parse(small_spec());
    WorkerPool one(1), two(2);
    long progress_calls = 0;
    const auto a = run_tuning(spec, one, [&](const TuneProgress&) { ++progress_calls; });
    const auto b = run_tuning(spec, two);
    QVERIFY2(a.best_cost < a.start_cost, qPrintable(QString("%1 vs %2").arg(a.best_cost).arg(a.start_cost)));
    QVERIFY(progress_calls > 0);
    QCOMPARE(a.history.size(), std::size_t(1 + a.cma_evaluations + a.polish_evaluations));
    QVERIFY(a.cma_evaluations <= 36);
    QVERIFY(a.polish_evaluations > 0 && a.polish_evaluations <= 8);
    QCOMPARE(std::string(a.history.front().phase), std::string("start"));
    QCOMPARE(a.history.front().cost, a.start_cost);
    // The best is one of the evaluations, and no evaluation beats it.
    double min = INFINITY;
    for (const auto& h : a.history) min = std::min(min, h.cost);
    QCOMPARE(a.best_cost, min);
    QCOMPARE(a.history[static_cast<std::size_t>(a.best_evaluation)].gains, a.best_gains);
    for (std::size_t i = 0; i < spec.gains.size(); ++i)
      QVERIFY(a.best_gains[i] >= spec.gains[i].min && a.best_gains[i] <= spec.gains[i].max);
    // The tuned gains re-run give the recorded cost; the reference is the scenario's own.
    QCOMPARE(a.tuned.cost, a.best_cost);
    QCOMPARE(a.reference.gains, (std::vector<double>{8.0, 0.1}));
    QCOMPARE(a.reference.cost, a.start_cost);
    // One or two jobs: the same evaluations, bit for bit.
    QCOMPARE(tune_history_csv(spec, a), tune_history_csv(spec, b));
    const auto csv = tune_history_csv(spec, a);
    QVERIFY(csv.rfind("evaluation,phase,cost,hosm_W,hosm_lambda\n", 0) == 0);
  }

  void one_gain_is_polished_too() {
    // NLopt's BOBYQA needs two dimensions; one gain is polished by COBYLA.
    auto doc = small_spec();
    doc["gains"].erase(1);
    doc["optimizer"]["max_evaluations"] = 12;
    doc["optimizer"]["polish_evaluations"] = 5;
    const auto spec = parse(doc);
    WorkerPool pool(1);
    const auto r = run_tuning(spec, pool);
    QVERIFY(r.polish_evaluations > 0 && r.polish_evaluations <= 5);
    QVERIFY2(r.polish_note.find("COBYLA") != std::string::npos, r.polish_note.c_str());
    QVERIFY(r.best_cost <= r.start_cost);
  }

  void result_json_holds_the_figures() {
    auto doc = small_spec();
    doc["optimizer"]["max_evaluations"] = 12;
    const auto spec = parse(doc);
    WorkerPool pool(1);
    const auto r = run_tuning(spec, pool);
    const json j = json::parse(tune_result_json(spec, r, "test"));
    QCOMPARE(j["format"].get<std::string>(), std::string("smc-workbench-tune-result"));
    QCOMPARE(j["best"]["cost"].get<double>(), r.best_cost);
    QCOMPARE(j["best"]["gains"]["hosm_W"].get<double>(), r.best_gains[0]);
    QCOMPARE(j["counts"]["evaluations"].get<long>(), static_cast<long>(r.history.size()));
    QCOMPARE(j["cost_history"].size(), r.generations.size());
    QVERIFY(j["reference"]["nominal_metrics"].contains("chattering_tv_A_per_s"));
    QCOMPARE(j["scenario"]["gains"]["hosm_W"].get<double>(), r.best_gains[0]);
    QVERIFY(j.contains("wall_time_s"));
  }

  void cancel_stops_after_a_generation() {
    const auto spec = parse(small_spec());
    WorkerPool pool(1);
    std::atomic<bool> stop{false};
    const auto r = run_tuning(
        spec, pool, [&](const TuneProgress&) { stop = true; }, &stop);
    QVERIFY(r.cancelled);
    QCOMPARE(r.generations.size(), std::size_t{1});
  }

  void robust_cost_is_over_common_draws_and_checked_on_held_out_ones() {
    auto doc = small_spec();
    doc["optimizer"]["max_evaluations"] = 12;
    doc["optimizer"]["polish_evaluations"] = 0;
    doc["robust"] = json::parse(R"({"draws": 3, "held_out": 4, "aggregate": "worst",
      "axes": [{"key": "plant.J_kg_m2", "kind": "uniform", "min": 0.8, "max": 2, "relative": true},
               {"key": "plant.R_r_Ohm", "kind": "normal", "mean": 1, "sd": 0.1, "relative": true}]})");
    const auto spec = parse(doc);
    QVERIFY(spec.uncertainty.has_value());
    // The drive keeps the nominal estimates while the plant is drawn.
    QCOMPARE(spec.uncertainty->base.sim.estimates_follow_plant, 0.0);
    WorkerPool pool(2);
    const auto r = run_tuning(spec, pool);
    // The start's cost is the worst of its runs on draws 0, 1, 2 (the same draws as a sweep's).
    auto draws =
        std::get<std::vector<Scenario>>(draw_scenarios(*spec.uncertainty, spec.uncertainty->base, 0, 3));
    double worst = 0;
    for (auto& d : draws) {
      QVERIFY(d.plant.J_kg_m2 != spec.base.plant.J_kg_m2);
      QCOMPARE(d.drive.est_R_r_Ohm, spec.uncertainty->base.drive.est_R_r_Ohm);
      worst = std::max(worst, run_cost(spec, d, run_scenario(d)));
    }
    QCOMPARE(r.start_cost, worst);
    QVERIFY(r.best_cost <= r.start_cost);
    QCOMPARE(r.runs, 3L * static_cast<long>(r.history.size() + 2) + 2 + 2 * 4);
    for (const auto* c : {&r.reference, &r.tuned}) {
      QCOMPARE(c->held_out.draws, std::size_t{4});
      QVERIFY(c->held_out.worst_draw >= 3 && c->held_out.worst_draw < 7);  // never a tuning draw
      QCOMPARE(c->held_out.metric_median.size(), std::size(kMetricFields));
      QVERIFY(c->held_out.worst_cost >= c->held_out.mean_cost);
      QCOMPARE(c->held_out.cost, c->held_out.worst_cost);  // aggregate "worst"
    }
    // Held-out draws are other plants than the tuning's.
    auto held =
        std::get<std::vector<Scenario>>(draw_scenarios(*spec.uncertainty, spec.uncertainty->base, 3, 4));
    for (const auto& h : held)
      for (const auto& d : draws) QVERIFY(h.plant.J_kg_m2 != d.plant.J_kg_m2);
    const json j = json::parse(tune_result_json(spec, r, "test"));
    QCOMPARE(j["tuned"]["held_out"]["draws"].get<int>(), 4);
  }

  void robust_errors_name_the_key_data() {
    QTest::addColumn<QString>("robust");
    QTest::addColumn<QString>("expected");
    QTest::newRow("no axes") << R"({"draws": 4})"
                             << "robust.axes is missing";
    QTest::newRow("axes, no draws") << R"({"axes": [{"key": "plant.J_kg_m2", "kind": "uniform", "min": 0.05,
      "max": 0.1}]})"
                                    << "robust.draws and held_out are 0";
    QTest::newRow("grid axis")
        << R"({"draws": 2, "axes": [{"key": "plant.J_kg_m2", "kind": "uniform", "min": 0.05,
      "max": 0.1}, {"key": "plant.R_r_Ohm", "kind": "values", "values": [0.7, 0.8]}]})"
        << "robust.axes[1].kind must be a random kind";
    QTest::newRow("lhs has no held-out draws")
        << R"({"draws": 2, "held_out": 2, "axes": [{"key": "plant.J_kg_m2",
      "kind": "lhs", "min": 0.05, "max": 0.1}]})"
        << "LHS";
    QTest::newRow("sweep's own check") << R"({"draws": 2, "axes": [{"key": "plant.J_kg_m2", "kind": "uniform",
      "min": 0.05}]})"
                                       << "robust: axes[0]";
    QTest::newRow("unknown") << R"({"draws": 2, "spread": 1})"
                             << "unknown key robust.spread";
  }
  void robust_errors_name_the_key() {
    QFETCH(QString, robust);
    QFETCH(QString, expected);
    auto doc = small_spec();
    doc["robust"] = json::parse(robust.toStdString());
    auto r = tune_spec_from_json(doc.dump(), "");
    QVERIFY2(std::holds_alternative<std::string>(r), "the spec was accepted");
    const auto& e = std::get<std::string>(r);
    QVERIFY2(e.find(expected.toStdString()) != std::string::npos, e.c_str());
  }

  void preset_loads_data() {
    QTest::addColumn<QString>("file");
    QTest::newRow("hosm-paper") << "hosm-paper.json";
    QTest::newRow("hosm-robust") << "hosm-robust.json";
  }
  void preset_loads() {
    QFETCH(QString, file);
    auto r = load_tune_spec_file(SMC_TUNES_DIR "/" + file.toStdString());
    if (auto* e = std::get_if<std::string>(&r)) QFAIL(e->c_str());
    const auto& s = std::get<TuneSpec>(r);
    QCOMPARE(s.gains.size(), std::size_t{4});
    QVERIFY(std::isfinite(s.cost.current_cap_A));  // a current cap
    bool chattering = false;
    for (const auto& t : s.terms)
      chattering |= std::string(kMetricFields[t.metric].key).rfind("chattering", 0) == 0 && t.weight > 0;
    QVERIFY(chattering);
    QVERIFY(s.optimizer.max_evaluations <= 3000);
  }

  void schema_lists_the_tables() {
    const json j = json::parse(tune_spec_json_schema());
    const auto& p = j["properties"];
    const auto keys = p["gains"]["items"]["properties"]["key"]["enum"];
    QVERIFY(std::find(keys.begin(), keys.end(), "hosm_W") != keys.end());
    QVERIFY(std::find(keys.begin(), keys.end(), "hosm_form") == keys.end());  // an enumeration: not tunable
    const auto metrics = p["cost"]["properties"]["terms"]["items"]["properties"]["metric"]["enum"];
    QCOMPARE(metrics.size(), std::size(kMetricFields));
    for (const auto& row : tune_optimizer_param_table())
      QCOMPARE(p["optimizer"]["properties"][row.spec.key]["default"].get<double>(), row.spec.default_value);
    QVERIFY(p["robust"]["properties"].contains("draws"));
    QVERIFY(j["$defs"]["scenario"]["properties"].contains("gains"));
  }
};

QTEST_GUILESS_MAIN(TestTune)
#include "test_tune.moc"
