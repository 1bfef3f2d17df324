// Test 2: the time-domain model at a held rotor speed against the per-phase equivalent circuit with
// Rc across Lm, solved here with phasors (independent of the model's code):
//   Z = Rs + j w Lls + [ Rc || j w Lm || (Rr/s + j w Llr) ],  I_s = V/Z,
//   E = V - I_s (Rs + j w Lls),  I_r = E / (Rr/s + j w Llr),
//   Te = 3 |I_r|^2 (Rr/s) / (w/p)      (rms phasors; air-gap power over synchronous speed)
#include <QTest>
#include <cmath>
#include <complex>
#include <numbers>

#include "model/experiments.h"

using namespace smc::model;
using cd = std::complex<double>;

class TestSteadyState : public QObject {
  Q_OBJECT
 private slots:
  void matchesEquivalentCircuit_data() {
    QTest::addColumn<double>("slip");
    QTest::addColumn<double>("Rc");
    QTest::addColumn<double>("frequency");
    for (double slip : {0.005, 0.02, 0.05, 0.15, 0.5, 1.0, -0.03})
      QTest::addRow("slip %.3f Rc 320", slip) << slip << 320.0 << 50.0;
    QTest::addRow("slip 0.05 Rc 80") << 0.05 << 80.0 << 50.0;
    QTest::addRow("slip 0.05 Rc 320 at 20 Hz") << 0.05 << 320.0 << 20.0;
  }

  void matchesEquivalentCircuit() {
    QFETCH(double, slip);
    QFETCH(double, Rc);
    QFETCH(double, frequency);
    PlantParams p;
    p.R_c_Ohm = Rc;
    const SupplySettings supply{230.0 * frequency / 50.0, frequency};  // constant V/f
    const auto res = run_locked_steady_state(p, supply, slip);
    QVERIFY(std::holds_alternative<SteadyStateResult>(res));
    const auto& r = std::get<SteadyStateResult>(res);

    const double w = 2 * std::numbers::pi * frequency;
    const double Rr = p.R_r_Ohm + p.turns_ratio * p.turns_ratio * p.R_r_ext_Ohm;
    const cd Zr = Rr / slip + cd(0, w * p.L_lr_H);
    const cd Zm = 1.0 / (1.0 / Rc + 1.0 / cd(0, w * p.L_m_H));
    const cd Zp = 1.0 / (1.0 / Zm + 1.0 / Zr);
    const cd Zs = p.R_s_Ohm + cd(0, w * p.L_ls_H);
    const double V = supply.line_voltage_V_rms / std::sqrt(3.0);
    const cd Is = V / (Zs + Zp);
    const cd Ir = (V - Is * Zs) / Zr;
    const double Te = 3.0 * std::norm(Ir) * (Rr / slip) / (w / p.pole_pairs);
    const double I = std::abs(Is);
    const double P_in = 3.0 * V * std::real(Is);

    qInfo("slip %.3f: Te %.5g vs %.5g N m, Is %.5g vs %.5g A rms", slip, r.torque_N_m, Te,
          r.stator_current_A_rms, I);
    QVERIFY(std::abs(r.torque_N_m - Te) <= 0.005 * std::abs(Te));
    QVERIFY(std::abs(r.stator_current_A_rms - I) <= 0.005 * I);
    QVERIFY(std::abs(r.input_power_W - P_in) <= 0.005 * std::abs(P_in));
  }
};

QTEST_APPLESS_MAIN(TestSteadyState)
#include "test_steady_state.moc"
