// Sweep specs (model/sweep_spec.h) and their points (model/sweep.h): the presets read, every refusal names
// its key, draws are deterministic and independent of the order points are made in, the same draw is the
// same plant for every controller and candidate, LHS fills every stratum once, the estimates stay nominal
// for plant axes, and the canonical form reads back to the same spec.
#include <QTest>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "model/sweep.h"
#include "model/sweep_spec.h"

using namespace smc::model;

namespace {

std::string spec_text(const std::string& body) {
  return R"({"format": "smc-workbench-sweep", "version": 1)" + std::string(body.empty() ? "" : ", ") + body +
         "}";
}

SweepSpec parse(const std::string& body) {
  auto r = sweep_spec_from_json(spec_text(body), SMC_SCENARIOS_DIR);
  if (auto* e = std::get_if<std::string>(&r)) qFatal("unexpected error: %s", e->c_str());
  return std::get<SweepSpec>(std::move(r));
}

std::string error_of(const std::string& text) {
  auto r = sweep_spec_from_json(text, SMC_SCENARIOS_DIR);
  if (std::holds_alternative<SweepSpec>(r)) return "(accepted)";
  return std::get<std::string>(r);
}

const char* kRandomAxes = R"("axes": [
    {"key": "gains.hosm_W", "kind": "values", "values": [4, 8]},
    {"key": "plant.J_kg_m2", "kind": "normal", "mean": 1, "sd": 0.1, "relative": true},
    {"key": "plant.R_r_Ohm", "kind": "uniform", "min": 0.5, "max": 1.0},
    {"key": "plant.L_m_H", "kind": "truncated_normal", "mean": 0.063, "sd": 0.02, "min": 0.05, "max": 0.07},
    {"key": "plant.F_c_N_m", "kind": "log_uniform", "min": 0.001, "max": 0.1}],
  "controllers": ["hosm", "sgn", "ppi"], "points": 200, "seed": 42)";

// The error of a result, "" when it holds a value (QVERIFY2 evaluates its message every time).
template <class T>
const char* message(const std::variant<T, std::string>& r) {
  const auto* e = std::get_if<std::string>(&r);
  return e ? e->c_str() : "";
}

}  // namespace

class TestSweepSpec : public QObject {
  Q_OBJECT

 private slots:
  void presetsRead_data() {
    QTest::addColumn<QString>("file");
    QTest::addColumn<qulonglong>("points");
    QTest::newRow("fig11-rho") << "fig11-rho.json" << 10ull;
    QTest::newRow("fig11-rho-lambda1") << "fig11-rho-lambda1.json" << 10ull;
    QTest::newRow("robustness-map") << "robustness-map.json" << 196ull;
    QTest::newRow("monte-carlo-plant") << "monte-carlo-plant.json" << 4000ull;
    QTest::newRow("bench-gain-grid") << "bench-gain-grid.json" << 10000ull;
  }
  void presetsRead() {
    QFETCH(QString, file);
    QFETCH(qulonglong, points);
    auto r = load_sweep_spec_file(std::string(SMC_SWEEPS_DIR "/") + file.toStdString());
    QVERIFY2(std::holds_alternative<SweepSpec>(r), message(r));
    const auto& spec = std::get<SweepSpec>(r);
    QCOMPARE(static_cast<qulonglong>(spec.point_count()), points);
    QVERIFY(!spec.description.empty());
    // Every point's scenario is valid (a sample of them for the large ones).
    for (std::size_t k = 0; k < spec.point_count(); k += 1 + spec.point_count() / 50)
      QVERIFY2(std::holds_alternative<Scenario>(point_scenario(spec, k)), std::to_string(k).c_str());
  }

  void fig11PresetsDiffer() {
    auto a = std::get<SweepSpec>(load_sweep_spec_file(SMC_SWEEPS_DIR "/fig11-rho.json"));
    auto b = std::get<SweepSpec>(load_sweep_spec_file(SMC_SWEEPS_DIR "/fig11-rho-lambda1.json"));
    QCOMPARE(a.base.gains.hosm_lambda, 0.1);
    QCOMPARE(b.base.gains.hosm_lambda, 1.0);
    QCOMPARE(sweep_point(a, 8).values[0], 0.9);  // 15 digits: not 0.8999999999999999
  }

  void errorsNameTheKey_data() {
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("expected");
    const auto row = [](const char* name, const std::string& text, const char* expected) {
      QTest::newRow(name) << QString::fromStdString(text) << QString(expected);
    };
    row("not json", "{", "not valid JSON");
    row("format", R"({"version": 1})", "\"format\" must be");
    row("version", R"({"format": "smc-workbench-sweep", "version": 2})", "version 2");
    row("unknown top key", spec_text(R"("axis": [])"), "unknown key axis");
    row("controller", spec_text(R"("controllers": ["hosm", "pid"])"),
        "controllers[1]: unknown controller \"pid\" (hosm, sgn");
    row("controller twice", spec_text(R"("controllers": ["sgn", "sgn"])"),
        "controllers[1]: \"sgn\" is listed twice");
    row("group", spec_text(R"("axes": [{"key": "gain.hosm_W", "kind": "values", "values": [1]}])"),
        "axes[0].key: unknown group 'gain' in gain.hosm_W (groups: plant, inverter");
    row("key", spec_text(R"("axes": [{"key": "gains.hosm_X", "kind": "values", "values": [1]}])"),
        "axes[0].key: unknown key gains.hosm_X (gains keys: hosm_beta_per_s, hosm_rho");
    row("no dot", spec_text(R"("axes": [{"key": "hosm_W", "kind": "values", "values": [1]}])"),
        "is not group.key");
    row("kind", spec_text(R"("axes": [{"key": "gains.hosm_W", "kind": "grid"}])"),
        "axes[0].kind: unknown kind 'grid' (values, linear, log, uniform");
    row("field of kind",
        spec_text(
            R"("axes": [{"key": "gains.hosm_W", "kind": "linear", "from": 1, "to": 2, "count": 2, "mean": 1}])"),
        "axes[0].mean: not a field of a linear axis (allowed: key, kind, relative, from, to, count)");
    row("count",
        spec_text(R"("axes": [{"key": "gains.hosm_W", "kind": "linear", "from": 1, "to": 2, "count": 0}])"),
        "axes[0].count must be an integer from 1 to");
    row("missing field",
        spec_text(R"("axes": [{"key": "gains.hosm_W", "kind": "linear", "from": 1, "count": 3}])"),
        "axes[0].to is missing");
    row("value range",
        spec_text(R"("axes": [{"key": "gains.hosm_rho", "kind": "values", "values": [0.5, 1.5]}])"),
        "axes[0].values[1] (gains.hosm_rho): value 1.5 is not allowed: hosm_rho (rho) = 1.5 is above");
    row("relative range",
        spec_text(
            R"("axes": [{"key": "gains.hosm_rho", "kind": "values", "values": [3], "relative": true}])"),
        "(relative: times the base value 0.5)");
    row("linear range",
        spec_text(R"("axes": [{"key": "gains.hosm_rho", "kind": "linear", "from": 0, "to": 1, "count": 3}])"),
        "axes[0] value 0 (gains.hosm_rho): value 0 is not allowed");
    row("log",
        spec_text(R"("axes": [{"key": "gains.hosm_W", "kind": "log", "from": 0, "to": 2, "count": 3}])"),
        "a log axis needs from > 0 and to > 0");
    row("min max",
        spec_text(R"("axes": [{"key": "gains.hosm_W", "kind": "uniform", "min": 2, "max": 1}], "points": 3)"),
        "axes[0] (gains.hosm_W): min must be below max");
    row("bound range",
        spec_text(R"("axes": [{"key": "plant.J_kg_m2", "kind": "lhs", "min": -1, "max": 1}], "points": 3)"),
        "axes[0].min (plant.J_kg_m2): the bound -1 is not allowed");
    row("sd",
        spec_text(R"("axes": [{"key": "plant.J_kg_m2", "kind": "normal", "mean": 1, "sd": 0}], "points": 3)"),
        "sd must be above 0");
    row("integer",
        spec_text(
            R"("axes": [{"key": "plant.pole_pairs", "kind": "uniform", "min": 1, "max": 3}], "points": 3)"),
        "takes whole numbers only");
    row("integer grid",
        spec_text(R"("axes": [{"key": "plant.pole_pairs", "kind": "values", "values": [1.5]}])"),
        "must be a whole number");
    row("enum name",
        spec_text(R"("axes": [{"key": "load.condition", "kind": "values", "values": ["heavy"]}])"),
        "axes[0].values[0]: unknown value \"heavy\" of load.condition (nominal, inertia, dcload, profile)");
    row("twice",
        spec_text(
            R"("axes": [{"key": "gains.hosm_W", "kind": "values", "values": [1]}, {"key": "gains.W", "kind": "values", "values": [2]}])"),
        "axes[1].key: gains.hosm_W is already axes[0]");
    row("points missing",
        spec_text(R"("axes": [{"key": "plant.J_kg_m2", "kind": "uniform", "min": 0.05, "max": 0.07}])"),
        "points is missing");
    row("points without random",
        spec_text(R"("axes": [{"key": "gains.hosm_W", "kind": "values", "values": [1]}], "points": 3)"),
        "points is the number of random draws: it needs a random or lhs axis");
    row("seed", spec_text(R"("seed": -1)"), "seed must be an integer from 0");
    row("estimates", spec_text(R"("estimates": "plant")"), "estimates must be \"nominal\"");
    row("base file", spec_text(R"("base": "no-such.json")"), "base: cannot open scenario");
    row("base object", spec_text(R"("base": {"gains": {"hosm_W": -1}})"),
        "base: gains.hosm_W (W) = -1 is below");
    row("too many",
        spec_text(R"("axes": [{"key": "gains.hosm_W", "kind": "linear", "from": 1, "to": 2, "count": 1000000},
        {"key": "gains.hosm_rho", "kind": "linear", "from": 0.1, "to": 1, "count": 1000000}])"),
        "more than 1000000000 points");
  }
  void errorsNameTheKey() {
    QFETCH(QString, text);
    QFETCH(QString, expected);
    const std::string e = error_of(text.toStdString());
    QVERIFY2(e.find(expected.toStdString()) != std::string::npos, e.c_str());
  }

  void pointOrderAndValues() {
    const auto spec = parse(R"("controllers": ["hosm", "sgn"], "axes": [
        {"key": "gains.hosm_W", "kind": "values", "values": [4, 8, 16]},
        {"key": "gains.hosm_rho", "kind": "log", "from": 0.1, "to": 1, "count": 2}])");
    QCOMPARE(spec.point_count(), std::size_t{12});
    // k = grid_index * controllers + controller; the last grid axis fastest.
    const auto p = sweep_point(spec, 7);  // grid 3: W = 8, rho = 1; sgn
    QCOMPARE(p.controller, smc::control::ControllerKind::sgn);
    QCOMPARE(p.values[0], 8.0);
    QCOMPARE(p.values[1], 1.0);
    auto s = std::get<Scenario>(point_scenario(spec, 7));
    QCOMPARE(s.gains.hosm_W, 8.0);
    QCOMPARE(s.gains.hosm_rho, 1.0);
    QCOMPARE(s.controller, smc::control::ControllerKind::sgn);
  }

  void drawsAreDeterministicAndOrderIndependent() {
    const auto a = parse(kRandomAxes);
    const auto b = parse(kRandomAxes);
    const std::size_t n = a.point_count();
    QCOMPARE(n, std::size_t{2 * 200 * 3});
    std::vector<std::vector<double>> forward, backward(n);
    for (std::size_t k = 0; k < n; ++k) forward.push_back(sweep_point(a, k).values);
    for (std::size_t k = n; k-- > 0;) backward[k] = sweep_point(b, k).values;
    QVERIFY(forward == backward);
    // A different seed draws differently.
    std::string other = kRandomAxes;
    other.replace(other.find("\"seed\": 42"), 10, "\"seed\": 43");
    QVERIFY(sweep_point(parse(other), 5).values[1] != forward[5][1]);
  }

  void commonRandomNumbers() {
    // Draw m is the same plant for every controller and grid point, and in a spec with other grid axes.
    const auto spec = parse(kRandomAxes);
    const std::size_t nc = spec.controllers.size(), m = 17;
    const auto base = sweep_point(spec, (0 * spec.draws + m) * nc + 0).values;
    for (std::size_t g = 0; g < spec.grid_size(); ++g)
      for (std::size_t c = 0; c < nc; ++c) {
        const auto v = sweep_point(spec, (g * spec.draws + m) * nc + c).values;
        for (std::size_t i = 1; i < v.size(); ++i) QCOMPARE(v[i], base[i]);
      }
    std::string fewer = kRandomAxes;
    fewer.replace(fewer.find("[4, 8]"), 6, "[2]");
    QCOMPARE(random_axis_value(parse(fewer), 2, m), random_axis_value(spec, 2, m));
    // apply_random_draw: two candidates (different gains) get the same plant.
    Scenario c1 = spec.base, c2 = spec.base;
    c2.gains.hosm_W = 12;
    QVERIFY(!apply_random_draw(spec, m, c1));
    QVERIFY(!apply_random_draw(spec, m, c2));
    QCOMPARE(c1.plant.J_kg_m2, c2.plant.J_kg_m2);
    QCOMPARE(c1.plant.R_r_Ohm, c2.plant.R_r_Ohm);
    QCOMPARE(c1.plant.J_kg_m2, base[1]);
    QCOMPARE(c2.gains.hosm_W, 12.0);  // the grid axis is left alone
    // Held-out draws are other m; draw_scenarios gives them in order.
    auto held = std::get<std::vector<Scenario>>(draw_scenarios(spec, c2, 1000, 3));
    QCOMPARE(held.size(), std::size_t{3});
    QCOMPARE(held[1].plant.R_r_Ohm, random_axis_value(spec, 2, 1001));
  }

  void distributions() {
    const auto spec = parse(kRandomAxes);
    double sum = 0, sum2 = 0;
    const double J0 = spec.base.plant.J_kg_m2;
    for (std::size_t m = 0; m < 2000; ++m) {
      const double j = random_axis_value(spec, 1, m) / J0;
      sum += j;
      sum2 += j * j;
      const double r = random_axis_value(spec, 2, m);
      QVERIFY(r >= 0.5 && r <= 1.0);
      const double lm = random_axis_value(spec, 3, m);
      QVERIFY(lm >= 0.05 && lm <= 0.07);
      const double fc = random_axis_value(spec, 4, m);
      QVERIFY(fc >= 0.001 && fc <= 0.1);
    }
    const double mean = sum / 2000, sd = std::sqrt(sum2 / 2000 - mean * mean);
    // Relative normal, mean 1 sd 0.1: the sample mean within 5 standard errors, the sd within 10 %.
    QVERIFY2(std::abs(mean - 1.0) < 5 * 0.1 / std::sqrt(2000.0), std::to_string(mean).c_str());
    QVERIFY2(std::abs(sd - 0.1) < 0.01, std::to_string(sd).c_str());
  }

  void lhsFillsEveryStratumOnce() {
    const auto spec = parse(R"("axes": [
        {"key": "plant.J_kg_m2", "kind": "lhs", "min": 0.03, "max": 0.09},
        {"key": "plant.R_r_Ohm", "kind": "lhs", "min": 0.5, "max": 1.0}], "points": 37)");
    for (std::size_t axis = 0; axis < 2; ++axis) {
      const auto& a = spec.axes[axis];
      std::set<long> strata;
      for (std::size_t m = 0; m < 37; ++m) {
        const double v = sweep_point(spec, m).values[axis];
        strata.insert(static_cast<long>(std::floor((v - a.min) / (a.max - a.min) * 37)));
      }
      QCOMPARE(strata.size(), std::size_t{37});
      QCOMPARE(*strata.begin(), 0L);
      QCOMPARE(*strata.rbegin(), 36L);
    }
    // The two axes are paired differently (not the same permutation).
    int same = 0;
    for (std::size_t m = 0; m < 37; ++m) {
      const auto v = sweep_point(spec, m).values;
      same += std::floor((v[0] - 0.03) / 0.06 * 37) == std::floor((v[1] - 0.5) / 0.5 * 37);
    }
    QVERIFY(same < 37);
    Scenario s = spec.base;
    QVERIFY(apply_random_draw(spec, 37, s)->find("LHS axis") != std::string::npos);
  }

  void estimatesStayNominalForPlantAxes() {
    const auto plant = parse(
        R"("base": "paper-inertia.json", "axes": [{"key": "plant.R_r_Ohm", "kind": "values", "values": [0.5, 1.0]}])");
    QVERIFY(plant.estimates_frozen);
    QCOMPARE(plant.base.sim.estimates_follow_plant, 0.0);
    QCOMPARE(plant.base.drive.est_R_r_Ohm, effective_rotor_resistance_Ohm(plant.base_as_given.plant));
    auto s = std::get<Scenario>(point_scenario(plant, 0));
    QCOMPARE(s.plant.R_r_Ohm, 0.5);
    QCOMPARE(effective_drive(s).est_R_r_Ohm, effective_rotor_resistance_Ohm(plant.base_as_given.plant));
    QCOMPARE(s.load.J_added_kg_m2, 0.06);  // the base file's condition
    const auto follow = parse(
        R"("estimates": "follow_plant", "axes": [{"key": "plant.R_r_Ohm", "kind": "values", "values": [0.5]}])");
    QVERIFY(!follow.estimates_frozen);
    QCOMPARE(follow.base.sim.estimates_follow_plant, 1.0);
    const auto gains = parse(R"("axes": [{"key": "gains.hosm_W", "kind": "values", "values": [4]}])");
    QVERIFY(!gains.estimates_frozen);
    QCOMPARE(gains.base.sim.estimates_follow_plant, 1.0);
  }

  void relativeAndConditionAxes() {
    // load.condition is applied first (it brings its preset), whatever its place among the axes.
    const auto spec = parse(
        R"("base": "paper-dcload.json", "axes": [{"key": "load.T0_N_m", "kind": "values", "values": [2], "relative": true},
        {"key": "load.condition", "kind": "values", "values": ["nominal", "dcload"]}])");
    const auto s = std::get<Scenario>(point_scenario(spec, 1));
    QCOMPARE(load_condition(s.load), LoadCondition::dc_load);
    QCOMPARE(s.load.T0_N_m, 2 * 3.74);
    const auto p = sweep_point(spec, 1);
    const std::string cmd = point_command(spec, p, "d/base.json", "d/point-1");
    QVERIFY2(cmd.find("--set load.condition=dcload --set load.T0_N_m=7.48") != std::string::npos,
             cmd.c_str());
  }

  void invalidDrawIsAPointWithItsCause() {
    // A normal draw below J's range is a point of status invalid naming the key, not an error of the spec.
    const auto spec = parse(
        R"("axes": [{"key": "plant.J_kg_m2", "kind": "normal", "mean": 0.01, "sd": 0.1}], "points": 40)");
    std::size_t invalid = 0;
    for (std::size_t k = 0; k < spec.point_count(); ++k) {
      auto s = point_scenario(spec, k);
      if (auto* e = std::get_if<std::string>(&s)) {
        ++invalid;
        QVERIFY2(e->find("axes[0]: plant.J_kg_m2 (J) = -") != std::string::npos, e->c_str());
      }
    }
    QVERIFY(invalid > 5 && invalid < 35);
  }

  void canonicalFormReadsBack() {
    for (const char* body : {kRandomAxes, R"("base": "paper-dcload.json", "name": "x", "axes": [
        {"key": "load.condition", "kind": "values", "values": ["dcload", 1]},
        {"key": "plant.R_c_Ohm", "kind": "values", "values": [100, "inf"]},
        {"key": "gains.hosm_rho", "kind": "values", "values": [0.7, 0.3], "relative": true},
        {"key": "gains.hosm_W", "kind": "log", "from": 1, "to": 30, "count": 7}])"}) {
      const auto a = parse(body);
      const std::string text = sweep_spec_canonical(a).dump();
      auto b = sweep_spec_from_json(text, "");
      QVERIFY2(std::holds_alternative<SweepSpec>(b), message(b));
      const auto& bs = std::get<SweepSpec>(b);
      QCOMPARE(sweep_spec_hash(bs), sweep_spec_hash(a));
      QCOMPARE(sweep_spec_canonical(bs).dump(), text);
      for (std::size_t k = 0; k < a.point_count(); k += 7)
        QVERIFY(sweep_point(a, k).values == sweep_point(bs, k).values);
    }
    // The hash covers the spec: another seed, another hash.
    std::string other = kRandomAxes;
    other.replace(other.find("\"seed\": 42"), 10, "\"seed\": 41");
    QVERIFY(sweep_spec_hash(parse(other)) != sweep_spec_hash(parse(kRandomAxes)));
  }

  void schemaListsKindsAndKeys() {
    const auto schema = nlohmann::json::parse(sweep_json_schema());
    const auto& kinds = schema["properties"]["axes"]["items"]["oneOf"];
    QCOMPARE(kinds.size(), std::size(kAxisKindNames));
    const auto keys = kinds[0]["properties"]["key"]["enum"];
    QVERIFY(std::find(keys.begin(), keys.end(), "gains.hosm_rho") != keys.end());
    QVERIFY(std::find(keys.begin(), keys.end(), "plant.J_kg_m2") != keys.end());
    QVERIFY(std::find(keys.begin(), keys.end(), "sim.duration_s") != keys.end());
  }
};

QTEST_GUILESS_MAIN(TestSweepSpec)
#include "test_sweep_spec.moc"
