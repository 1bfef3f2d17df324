// Test 6: bad parameters are refused with a message naming the parameter and its range; an
// unstable step stops the integration with the time, the variable and a clear cause.
#include <QTest>
#include <cmath>
#include <limits>

#include "model/experiments.h"

using namespace smc::model;

class TestValidation : public QObject {
  Q_OBJECT
 private slots:
  void defaultsAreValidAndMatchTheSpec() {
    const PlantParams p;
    QVERIFY(validate_plant(p).empty());
    QCOMPARE(p.R_s_Ohm, 0.55);
    QCOMPARE(p.R_c_Ohm, 320.0);
    QCOMPARE(p.J_kg_m2, 0.06);
    QVERIFY(std::abs(effective_rotor_resistance_Ohm(p) - (0.75 + 0.91 * 0.91 * 1.0)) < 1e-12);
    // The struct defaults and the table defaults are one definition.
    const auto from_table = defaults_from(plant_param_table());
    for (const auto& row : plant_param_table()) QCOMPARE(from_table.*row.field, p.*row.field);
  }

  void badValuesAreRefusedWithNameAndRange_data() {
    QTest::addColumn<QString>("key");
    QTest::addColumn<double>("value");
    QTest::addColumn<QString>("expected");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    QTest::addRow("negative inductance")
        << "L_ls_H" << -1e-3 << "L_ls_H (Lls) = -0.001 is below the allowed range (0, 10] H";
    QTest::addRow("zero inertia") << "J_kg_m2" << 0.0
                                  << "J_kg_m2 (J) = 0 is below the allowed range (0, 100] kg m^2";
    QTest::addRow("NaN resistance") << "R_s_Ohm" << nan << "R_s_Ohm (Rs) = nan is not a number";
    QTest::addRow("Rc zero") << "R_c_Ohm" << 0.0
                             << "R_c_Ohm (Rc) = 0 is below the allowed range (0, inf] Ohm";
    QTest::addRow("Rc negative") << "Rc" << -5.0 << "R_c_Ohm (Rc) = -5 is below";
    QTest::addRow("fractional pole pairs") << "p" << 2.5 << "pole_pairs (p) = 2.5 must be a whole number";
    QTest::addRow("unknown key") << "R_x" << 1.0 << "unknown parameter 'R_x'";
  }
  void badValuesAreRefusedWithNameAndRange() {
    QFETCH(QString, key);
    QFETCH(double, value);
    QFETCH(QString, expected);
    PlantParams p;
    const PlantParams before = p;
    const auto err = set_param(plant_param_table(), p, key.toStdString(), value);
    QVERIFY(err.has_value());
    QVERIFY2(QString::fromStdString(*err).startsWith(expected), err->c_str());
    for (const auto& row : plant_param_table()) QCOMPARE(p.*row.field, before.*row.field);  // unchanged
  }

  void infiniteRcIsAllowed() {
    PlantParams p;
    QVERIFY(!set_param(plant_param_table(), p, "Rc", kInf).has_value());
    QVERIFY(validate_plant(p).empty());
  }

  void crossFieldCheck() {
    PlantParams p;
    p.stribeck_alt = 1;
    p.F_st = 0;
    const auto errors = validate_plant(p);
    QCOMPARE(errors.size(), std::size_t{1});
    QVERIFY(errors[0].find("F_st") != std::string::npos);
  }

  void unstableStepStopsWithClearError() {
    const PlantParams p;
    DolSettings s;
    s.duration_s = 0.5;
    s.integrator.max_step_s = 30e-6;  // above the ~21 us RK4 limit
    int samples = 0;
    bool all_finite = true;
    const auto res = run_dol(p, s, [&](const DolSample& x) {
      ++samples;
      all_finite = all_finite && std::isfinite(x.x.i.i_dm_A) && std::isfinite(x.T_e_N_m);
    });
    QVERIFY(std::holds_alternative<SimFault>(res));
    const auto& f = std::get<SimFault>(res);
    qInfo("%s", f.message.c_str());
    QVERIFY(f.t_s > 0.0 && f.t_s < 0.5);
    QVERIFY(!f.variable.empty());
    QVERIFY(f.message.find("diverged at t = ") != std::string::npos);
    QVERIFY(f.message.find(f.variable) != std::string::npos);
    QVERIFY(f.message.find("exceeds the RK4 stability limit") != std::string::npos);
    QVERIFY(samples > 0);
    QVERIFY(all_finite);  // nothing non-finite ever reached the output
  }

  void faultIsSticky() {
    const PlantParams p;
    PlantSimulator sim(p, {Method::rk4, 40e-6});
    std::optional<SimFault> f;
    for (int k = 0; k < 10000 && !f; ++k) f = sim.advance(1e-4, {200.0, 0.0, 0.0});
    QVERIFY(f.has_value());
    const auto again = sim.advance(1e-4, {});
    QVERIFY(again.has_value());
    QCOMPARE(again->t_s, f->t_s);
    QVERIFY(std::isfinite(sim.state().i.i_ds_A));
  }
};

QTEST_APPLESS_MAIN(TestValidation)
#include "test_validation.moc"
