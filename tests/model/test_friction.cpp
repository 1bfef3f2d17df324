// Test 4: friction of eqs. 3-4. Odd symmetry, the paper's "equally distributed" magnitudes near
// 12 rad/s, the smooth sign's width, and the options of judgement calls 2 and 3.
#include <QTest>
#include <cmath>

#include "model/friction.h"

using namespace smc::model;

class TestFriction : public QObject {
  Q_OBJECT
 private slots:
  void oddSymmetryAndOpposesMotion() {
    const PlantParams p;
    for (double w : {1e-5, 1e-3, 0.1, 1.0, 5.0, 12.0, 50.0, 157.0}) {
      const double Tp = friction_terms(p, w).total_N_m();
      const double Tm = friction_terms(p, -w).total_N_m();
      QVERIFY(Tp > 0.0);
      QCOMPARE(Tm, -Tp);
    }
    QCOMPARE(friction_terms(p, 0.0).total_N_m(), 0.0);
  }

  void termsEquallyDistributedNear12() {
    // Viscous, windage and Coulomb each about 0.0085 N m near 12 rad/s; the fourth, static friction,
    // has that magnitude at standstill (its Stribeck decay removes it by 12 rad/s).
    const PlantParams p;
    const auto f = friction_terms(p, 12.0);
    for (double v : {f.viscous_N_m, f.windage_N_m, f.coulomb_N_m})
      QVERIFY(std::abs(v - 0.0085) < 0.1 * 0.0085);
    const double w_v = p.F_c_N_m / p.F_v_N_m_s_per_rad;               // viscous = Fc here
    const double w_w = std::sqrt(p.F_c_N_m / p.F_w_N_m_s2_per_rad2);  // windage = Fc here
    QVERIFY(w_v > 11.0 && w_v < 13.5);
    QVERIFY(w_w > 11.0 && w_w < 13.5);
    const auto f0 = friction_terms(p, 0.05);  // well above delta, well below the Stribeck speed
    QVERIFY(std::abs(f0.stribeck_N_m - p.F_s_N_m) < 0.01 * p.F_s_N_m);
    QVERIFY(f.stribeck_N_m < 0.01 * p.F_s_N_m);
    QVERIFY(std::abs(f.stribeck_N_m - p.F_s_N_m * std::exp(-p.F_st * 144.0) * 12.0 / (12.0 + 1e-4)) < 1e-15);
  }

  void smoothSignWidth() {
    const double d = 1e-4;
    QCOMPARE(smooth_sign(0.0, d), 0.0);
    QVERIFY(std::abs(smooth_sign(d, d) - 0.5) < 1e-15);
    QVERIFY(std::abs(smooth_sign(-d, d) + 0.5) < 1e-15);
    QVERIFY(std::abs(smooth_sign(9 * d, d) - 0.9) < 1e-15);
    QVERIFY(smooth_sign(1.0, d) > 0.9999);
    PlantParams p;
    p.F_v_N_m_s_per_rad = p.F_w_N_m_s2_per_rad2 = p.F_s_N_m = 0.0;
    QVERIFY(std::abs(friction_terms(p, d).total_N_m() - 0.5 * p.F_c_N_m) < 1e-15);
  }

  void optionsAndDisable() {
    PlantParams p;
    p.windage_literal = 1.0;  // Fw w^2: even in w
    QCOMPARE(friction_terms(p, -20.0).windage_N_m, friction_terms(p, 20.0).windage_N_m);
    p = PlantParams{};
    p.stribeck_alt = 1.0;  // exp(-(w/Fst)^2), Fst now a speed
    p.F_st = 2.0;
    QVERIFY(std::abs(friction_terms(p, 2.0).stribeck_N_m - p.F_s_N_m * std::exp(-1.0) * 2.0 / (2.0 + 1e-4)) <
            1e-15);
    p.friction_enabled = 0.0;
    QCOMPARE(friction_terms(p, 10.0).total_N_m(), 0.0);
  }
};

QTEST_APPLESS_MAIN(TestFriction)
#include "test_friction.moc"
