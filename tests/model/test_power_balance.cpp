// Test 3: power balance over a direct-on-line transient. Integrated over the run,
//   input = copper losses + core losses + (W_mag(T) - W_mag(0)) + mechanical work,
// with (amplitude-invariant d-q, hence the 3/2):
//   P_in = 3/2 (v_ds i_ds + v_qs i_qs),  P_cu = 3/2 (Rs |i_s|^2 + Rr |i_r|^2),
//   P_core = 3/2 Rc |i_s + i_r - i_m|^2,  W_mag = 3/4 (Lls |i_s|^2 + Llr |i_r|^2 + Lm |i_m|^2),
//   P_mech = Te w_r.
// Energies are integrated with Simpson's rule on the integrator's own steps.
#include <QTest>
#include <cmath>

#include "model/experiments.h"

using namespace smc::model;

namespace {
struct Powers {
  double in, cu, core, mech, w_mag;
};
Powers powers(const PlantSimulator& sim, const SupplySettings& s) {
  const auto& x = sim.state();
  const auto& c = sim.constants().machine;
  const auto& i = x.i;
  const auto u = three_phase_supply(s, sim.time_s());
  const double is2 = i.i_ds_A * i.i_ds_A + i.i_qs_A * i.i_qs_A;
  const double ir2 = i.i_dr_A * i.i_dr_A + i.i_qr_A * i.i_qr_A;
  const double im2 = i.i_dm_A * i.i_dm_A + i.i_qm_A * i.i_qm_A;
  const double icd = i.i_ds_A + i.i_dr_A - i.i_dm_A, icq = i.i_qs_A + i.i_qr_A - i.i_qm_A;
  return {1.5 * (u.v_ds_V * i.i_ds_A + u.v_qs_V * i.i_qs_A), 1.5 * (c.R_s_Ohm * is2 + c.R_r_Ohm * ir2),
          1.5 * c.R_c_Ohm * (icd * icd + icq * icq), sim.torque_N_m() * x.omega_r_rad_per_s,
          0.75 * (c.L_ls_H * is2 + c.L_lr_H * ir2 + c.L_m_H * im2)};
}
}  // namespace

class TestPowerBalance : public QObject {
  Q_OBJECT
 private slots:
  void energyIsConserved() {
    PlantParams p;
    const SupplySettings s{230.0, 50.0};
    IntegratorSettings integ;
    integ.max_step_s = 5e-6;
    PlantSimulator sim(p, integ);
    const double h = 5e-6;
    const int n = 60000;  // 0.3 s: run-up through the torque peak
    const auto supply = [&s](double t) { return three_phase_supply(s, t); };
    const Powers p0 = powers(sim, s);
    double E_in = 0, E_loss = 0, E_mech = 0;
    Powers a = p0;
    for (int k = 0; k < n; k += 2) {
      QVERIFY(!sim.advance_with(h, supply));
      const Powers b = powers(sim, s);
      QVERIFY(!sim.advance_with(h, supply));
      const Powers c = powers(sim, s);
      E_in += h / 3 * (a.in + 4 * b.in + c.in);
      E_loss += h / 3 * (a.cu + a.core + 4 * (b.cu + b.core) + c.cu + c.core);
      E_mech += h / 3 * (a.mech + 4 * b.mech + c.mech);
      a = c;
    }
    const double dW = a.w_mag - p0.w_mag;
    const double residual = E_in - E_loss - E_mech - dW;
    qInfo("E_in %.6g J, losses %.6g J, mechanical %.6g J, dW_mag %.6g J, residual %.3g (%.2g of input)", E_in,
          E_loss, E_mech, dW, residual, residual / E_in);
    QVERIFY(E_mech > 0.1 * E_in);  // a real transient, not a trivial one
    QVERIFY(std::abs(residual) < 1e-3 * E_in);
  }
};

QTEST_APPLESS_MAIN(TestPowerBalance)
#include "test_power_balance.moc"
