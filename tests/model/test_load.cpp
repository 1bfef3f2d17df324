// Load conditions: presets, the ramped DC load with ripple at hand-computed times, the user profile's
// interpolation and every parser error (each must name its line).
#include <QTest>
#include <cmath>

#include "model/load.h"

using namespace smc::model;

namespace {
bool near(double a, double b) {
  return std::abs(a - b) < 1e-9;
}

std::string parse_error(std::string_view csv) {
  auto r = parse_load_profile_csv(csv);
  const auto* e = std::get_if<std::string>(&r);
  return e != nullptr ? *e : std::string("(parsed)");
}
}  // namespace

class TestLoad : public QObject {
  Q_OBJECT
 private slots:
  void presets() {
    const auto nominal = load_preset(LoadCondition::nominal);
    QCOMPARE(nominal.condition, 0.0);
    QCOMPARE(nominal.J_added_kg_m2, 0.0);
    QCOMPARE(nominal.T0_N_m, 0.0);
    const auto inertia = load_preset(LoadCondition::high_inertia);
    QCOMPARE(inertia.condition, 1.0);
    QCOMPARE(0.06 + inertia.J_added_kg_m2, 0.12);  // machine J 0.06 doubled
    QCOMPARE(inertia.T0_N_m, 0.0);
    const auto dc = load_preset(LoadCondition::dc_load);
    QCOMPARE(dc.condition, 2.0);
    QCOMPARE(dc.J_added_kg_m2, 0.0);
    QCOMPARE(dc.T0_N_m, 3.74);  // 25 % of 14.96 N m
    QCOMPARE(dc.ripple_ratio, 0.1);
    QCOMPARE(dc.ripple_Hz, 100.0);
    QCOMPARE(full_rated_dc_load().T0_N_m, 14.96);
    QCOMPARE(full_rated_dc_load().condition, 2.0);
    for (const auto c : {LoadCondition::nominal, LoadCondition::high_inertia, LoadCondition::dc_load})
      QVERIFY(validate_load(load_preset(c), nullptr).empty());
    QCOMPARE(validate_load(load_preset(LoadCondition::user_profile), nullptr).size(), std::size_t{1});
    const auto d = defaults_from(load_param_table());
    QCOMPARE(d.ramp_start_s, -0.5);
    QCOMPARE(d.ramp_duration_s, 0.2);
  }

  void noActiveTorqueWithoutDcLoad() {
    LoadParams p;  // table defaults: condition 0 with T0 = 3.74 N m, which must not act
    QCOMPARE(load_torque_N_m(p, nullptr, 0.3), 0.0);
    p.condition = 1;
    QCOMPARE(load_torque_N_m(p, nullptr, 0.3), 0.0);
  }

  void dcLoadRampAndRipple() {
    const auto p = load_preset(LoadCondition::dc_load);  // ramp from -0.5 s over 0.2 s
    QCOMPARE(load_torque_N_m(p, nullptr, -0.6), 0.0);
    QCOMPARE(load_torque_N_m(p, nullptr, -0.5), 0.0);
    // t = -0.3975: ramp = 0.1025/0.2 = 0.5125, sin(2 pi 100 t) = sin(-79.5 pi) = +1.
    QVERIFY(near(load_torque_N_m(p, nullptr, -0.3975), 3.74 * 0.5125 * 1.1));
    // t = -0.4: ramp 0.5, sin(-80 pi) = 0.
    QVERIFY(near(load_torque_N_m(p, nullptr, -0.4), 1.87));
    // After the ramp: t = 2.5 ms, sin(pi/2) = 1; t = 7.5 ms, sin(3 pi/2) = -1; t = 1 s, sin = 0.
    QVERIFY(near(load_torque_N_m(p, nullptr, 0.0025), 4.114));
    QVERIFY(near(load_torque_N_m(p, nullptr, 0.0075), 3.366));
    QVERIFY(near(load_torque_N_m(p, nullptr, 1.0), 3.74));
    auto step = p;
    step.ramp_duration_s = 0.0;
    QCOMPARE(load_ramp(step, -0.5000001), 0.0);
    QCOMPARE(load_ramp(step, -0.5), 1.0);
    QVERIFY(near(load_torque_N_m(step, nullptr, -0.4), 3.74));
    QVERIFY(near(load_torque_N_m(full_rated_dc_load(), nullptr, 1.0), 14.96));
  }

  void profileInterpolation() {
    const LoadProfile prof{{{0.0, 0.0}, {1.0, 2.0}, {3.0, -2.0}}};
    QCOMPARE(prof.torque_at(-1.0), 0.0);
    QVERIFY(near(prof.torque_at(0.5), 1.0));
    QCOMPARE(prof.torque_at(1.0), 2.0);
    QVERIFY(near(prof.torque_at(2.0), 0.0));
    QVERIFY(near(prof.torque_at(2.5), -1.0));
    QCOMPARE(prof.torque_at(5.0), -2.0);
    auto p = load_preset(LoadCondition::user_profile);
    QVERIFY(validate_load(p, &prof).empty());
    QVERIFY(near(load_torque_N_m(p, &prof, 0.25), 0.5));
    const LoadProfile single{{{0.2, 1.5}}};
    QCOMPARE(single.torque_at(-3.0), 1.5);  // a single point is a constant
  }

  void parseValidCsv() {
    const auto r = parse_load_profile_csv(
        "# recorded on the rig\r\ntime_s, torque_N_m\r\n\r\n0, 0\r\n0.5,+1.5 # ramp\r\n  1.0 , -2e0\r\n");
    QVERIFY(std::holds_alternative<LoadProfile>(r));
    const auto& pts = std::get<LoadProfile>(r).points;
    QCOMPARE(pts.size(), std::size_t{3});
    QCOMPARE(pts[1].t_s, 0.5);
    QCOMPARE(pts[1].T_N_m, 1.5);
    QCOMPARE(pts[2].T_N_m, -2.0);
    // Without a header the first line is data.
    const auto r2 = parse_load_profile_csv("0,1\n1,2");
    QVERIFY(std::holds_alternative<LoadProfile>(r2));
    QCOMPARE(std::get<LoadProfile>(r2).points.size(), std::size_t{2});
  }

  void parseErrorsNameTheLine() {
    const auto non_numeric = parse_error("time,torque\n0,0\n0.1,abc\n");
    QVERIFY2(
        non_numeric.find("line 3") != std::string::npos && non_numeric.find("'abc'") != std::string::npos,
        non_numeric.c_str());
    const auto first_line_typo = parse_error("0,1x\n1,2\n");
    QVERIFY2(first_line_typo.find("line 1") != std::string::npos, first_line_typo.c_str());
    const auto not_finite = parse_error("0,0\n1,nan\n");
    QVERIFY2(not_finite.find("line 2") != std::string::npos, not_finite.c_str());
    const auto decreasing = parse_error("# c\n0,0\n0.5,1\n0.5,2\n");
    QVERIFY2(
        decreasing.find("line 4") != std::string::npos && decreasing.find("increase") != std::string::npos,
        decreasing.c_str());
    const auto columns = parse_error("t,T\n0,0\n1,2,3\n");
    QVERIFY2(columns.find("line 3") != std::string::npos && columns.find("found 3") != std::string::npos,
             columns.c_str());
    const auto one_column = parse_error("0,0\n1\n");
    QVERIFY2(
        one_column.find("line 2") != std::string::npos && one_column.find("found 1") != std::string::npos,
        one_column.c_str());
    const auto empty = parse_error("time,torque\n# nothing\n\n");
    QVERIFY2(empty.find("no data rows") != std::string::npos && empty.find("3 line") != std::string::npos,
             empty.c_str());
    QVERIFY(parse_error("").find("no data rows") != std::string::npos);
    const auto missing = read_load_profile_file("/nonexistent/profile.csv");
    QVERIFY(std::holds_alternative<std::string>(missing));
  }
};

QTEST_APPLESS_MAIN(TestLoad)
#include "test_load.moc"
