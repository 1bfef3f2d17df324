// The model's torque constant Kt, used by the eq. 8 gain check (gamma = Kt u_max / J) and the
// DC-load note, must be the plant's own: Te of eq. 2 (model/machine.h) per ampere of i_qs at
// rotor-flux orientation. Defect (issue 14): both wrote Kt = 1.5 p Lm^2/Lr i_d themselves and
// ignored torque_includes_p, so with the paper's literal eq. 2 (torque_includes_p = 0) they were off
// by the factor p.
#include <QTest>
#include <algorithm>
#include <cmath>
#include <string>

#include "model/gain_bounds.h"
#include "model/machine.h"
#include "model/runner.h"
#include "model/scenario.h"

using namespace smc::model;
using smc::control::ControllerKind;

namespace {

// Te / i_qs from the machine equations at rotor-flux orientation: i_dr = 0, i_dm = i_ds, and the
// rotor current cancels the q-axis rotor flux, i_qr = -(Lm/Lr) i_qs.
double plant_torque_per_A(const PlantParams& p, double i_d_A) {
  const auto c = machine_constants<double>(p);
  const double Lr = p.L_lr_H + p.L_m_H, i_q = 1.0;
  MachineCurrents<double> x;
  x.i_ds_A = x.i_dm_A = i_d_A;
  x.i_qs_A = i_q;
  x.i_qr_A = -p.L_m_H / Lr * i_q;
  x.i_qm_A = x.i_qs_A + x.i_qr_A;
  return air_gap_torque_N_m(c, x) / i_q;
}

}  // namespace

class TestTorqueConstant : public QObject {
  Q_OBJECT
 private slots:
  void gainCheckUsesThePlantsTorque_data() {
    QTest::addColumn<double>("torque_includes_p");
    QTest::newRow("p in Te") << 1.0;
    QTest::newRow("literal eq. 2") << 0.0;
  }
  void gainCheckUsesThePlantsTorque() {
    QFETCH(double, torque_includes_p);
    Scenario s = paper_scenario();
    s.plant.torque_includes_p = torque_includes_p;
    const double Kt = plant_torque_per_A(s.plant, static_cast<double>(s.drive.i_dse_ref_A));
    const auto b = estimate_gain_bounds(s);
    QVERIFY2(std::abs(b.Kt_N_m_per_A - Kt) <= 1e-12 * Kt, qPrintable(QString::number(b.Kt_N_m_per_A)));
    const double gamma = Kt * static_cast<double>(s.gains.hosm_u_max_A) / s.plant.J_kg_m2;
    QVERIFY(std::abs(b.gamma_nominal - gamma) <= 1e-12 * gamma);
  }

  // A DC load that needs 12 A of i*_qse with the plant's Kt is beyond hosm's 9 A output bound: the
  // note must say so (with Kt p times too large it computed 6 A and said nothing).
  void dcLoadNoteUsesThePlantsTorque_data() { gainCheckUsesThePlantsTorque_data(); }
  void dcLoadNoteUsesThePlantsTorque() {
    QFETCH(double, torque_includes_p);
    Scenario s = paper_scenario(ControllerKind::hosm, LoadCondition::dc_load);
    s.plant.torque_includes_p = torque_includes_p;
    const double Kt = plant_torque_per_A(s.plant, static_cast<double>(s.drive.i_dse_ref_A));
    s.load.T0_N_m = 12.0 * Kt / (1.0 + s.load.ripple_ratio);
    const std::string note = load_capacity_note(s);
    QVERIFY2(note.find("needs about 12 A") != std::string::npos, note.c_str());
    s.load.T0_N_m = 8.0 * Kt / (1.0 + s.load.ripple_ratio);  // within the bound: no note
    QCOMPARE(load_capacity_note(s), std::string());
  }

  // Every controller's own output bound (its registry entry) decides the note: a load needing 1 A
  // more than the bound is named with that gain's key. (sigmoid and lpf-sgn, bounded by k, had no
  // note below the 15 A limit: the bounds were a switch over three controllers.)
  void dcLoadNoteUsesEachControllersBound() {
    for (const auto& c : smc::control::kControllers) {
      Scenario s = paper_scenario(c.kind, LoadCondition::dc_load);
      const double Kt = plant_torque_per_A(s.plant, static_cast<double>(s.drive.i_dse_ref_A));
      const double bound_A =
          std::min(static_cast<double>(s.gains.*c.bound), static_cast<double>(s.gains.i_q_limit_A));
      s.load.T0_N_m = (bound_A + 1.0) * Kt / (1.0 + s.load.ripple_ratio);
      const std::string note = load_capacity_note(s);
      const char* key = "";
      for (const auto& row : smc::control::controller_gain_table())
        if (row.field == c.bound) key = row.spec.key;
      QVERIFY2(note.find(std::string("(") + key + ")") != std::string::npos,
               (std::string(c.name) + ": " + note).c_str());
    }
  }
};

QTEST_APPLESS_MAIN(TestTorqueConstant)
#include "test_torque_constant.moc"
