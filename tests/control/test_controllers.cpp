// The position-control laws of control/position_controller.h against hand-computed values, and the
// gain table against the spec's Tables 1-2. Expected numbers are worked out in the comments.
#include <QTest>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "control/controller_params.h"
#include "control/position_controller.h"

using namespace smc::control;

namespace {

constexpr double kTol = 1e-12;

// In with the references at zero, so that theta_err = theta and omega_err = omega.
PositionControllerIn at(double theta_rad, double omega_rad_per_s) {
  return {0.0, 0.0, theta_rad, omega_rad_per_s};
}

// s = omega for theta = 0, whatever beta is.
PositionControllerOut step_at_s(ControllerKind kind, const ControllerGains& g, PositionControllerState& st,
                                double s, double dt_s = 1e-3) {
  return position_controller_step(kind, g, st, at(0.0, s), dt_s);
}

bool near(double a, double b, double tol = kTol) {
  return std::abs(a - b) <= tol;
}

}  // namespace

class TestControllers : public QObject {
  Q_OBJECT
 private slots:
  void namesRoundTrip() {
    QCOMPARE(kControllerCount, std::size_t{8});
    const char* expected[] = {"hosm", "sgn", "slotine", "ppi", "sigmoid", "lpf-sgn", "reaching-law", "tanh"};
    for (std::size_t i = 0; i < kControllerCount; ++i) {
      const auto kind = static_cast<ControllerKind>(i);
      QCOMPARE(QString(controller_name(kind)), QString(expected[i]));
      ControllerKind parsed = ControllerKind::hosm;
      QVERIFY(parse_controller(expected[i], parsed));
      QCOMPARE(parsed, kind);
      QCOMPARE(kAllControllerKinds[i], kind);
    }
    ControllerKind k = ControllerKind::slotine;
    QVERIFY(!parse_controller("lpf_sgn", k));
    QVERIFY(!parse_controller("HOSM", k));
    QVERIFY(!parse_controller("", k));
    QVERIFY(!parse_controller(nullptr, k));
    QCOMPARE(k, ControllerKind::slotine);  // unchanged on failure
  }

  void gainTableDefaultsAreTheSpecs() {
    const double inf = std::numeric_limits<double>::infinity();
    struct Row {
      const char* key;
      double value;
    };
    // Spec Tables 1-2 and section 5-7 (typed here, not copied from the table).
    // clang-format off
    const Row expected[] = {
      {"hosm_beta_per_s", 1.0}, {"hosm_rho", 0.5}, {"hosm_W", 8.0}, {"hosm_lambda", 0.1},
      {"hosm_u_max_A", 9.0}, {"hosm_s0_rad_per_s", inf}, {"hosm_form", 0.0}, {"sgn_beta_per_s", 5.0},
      {"sgn_k_A", 9.0}, {"slot_beta_per_s", 10.0}, {"slot_k_A", 9.0}, {"slot_phi_rad_per_s", 0.8},
      {"ppi_KPP_per_s", 100.0}, {"ppi_KPS_A_s_per_rad", 6.0}, {"ppi_KIS_A_per_rad", 50.0},
      {"ppi_speed_ff", 0.0}, {"sigmoid_beta_per_s", 5.0}, {"sigmoid_k_A", 9.0},
      {"sigmoid_delta_rad_per_s", 0.05}, {"lpf_beta_per_s", 5.0}, {"lpf_k_A", 9.0},
      {"lpf_cutoff_Hz", 50.0}, {"rl_beta_per_s", 5.0}, {"rl_KL_A_s_per_rad", 5.0}, {"rl_U_A", 1.0},
      {"i_q_limit_A", 15.0}, {"tanh_beta_per_s", 5.0}, {"tanh_k_A", 9.0}, {"tanh_phi_rad_per_s", 0.1}};
    // clang-format on
    const auto table = controller_gain_table();
    QCOMPARE(table.size(), std::size(expected));
    const ControllerGains defaults{};
    for (std::size_t i = 0; i < table.size(); ++i) {
      const auto& row = table[i];
      QCOMPARE(QString(row.spec.key), QString(expected[i].key));
      QCOMPARE(row.spec.default_value, expected[i].value);
      QCOMPARE(static_cast<double>(defaults.*row.field), expected[i].value);
      QVERIFY2(check_param(row.spec, row.spec.default_value) == ParamCheck::ok, row.spec.key);
      QVERIFY2(std::strlen(row.spec.help) > 10 && std::strlen(row.spec.unit) > 0, row.spec.key);
      for (std::size_t j = 0; j < i; ++j) QVERIFY(std::strcmp(table[j].spec.key, row.spec.key) != 0);
    }
    // A few ranges that matter: rho in (0, 1], s0 may be +inf, zero gains rejected where they break a law.
    auto spec_of = [&](const char* key) {
      for (const auto& r : table)
        if (std::strcmp(r.spec.key, key) == 0) return r.spec;
      return ParamSpec{};
    };
    QCOMPARE(check_param(spec_of("hosm_rho"), 0.0), ParamCheck::below_min);
    QCOMPARE(check_param(spec_of("hosm_rho"), 1.0), ParamCheck::ok);
    QCOMPARE(check_param(spec_of("hosm_rho"), 1.01), ParamCheck::above_max);
    QCOMPARE(check_param(spec_of("hosm_s0_rad_per_s"), inf), ParamCheck::ok);
    QCOMPARE(check_param(spec_of("hosm_form"), 0.5), ParamCheck::not_integer);
    QCOMPARE(check_param(spec_of("hosm_form"), 2.0), ParamCheck::above_max);
    QCOMPARE(check_param(spec_of("ppi_speed_ff"), 1.0), ParamCheck::ok);
    for (const char* key : {"slot_phi_rad_per_s", "sigmoid_delta_rad_per_s", "lpf_cutoff_Hz", "i_q_limit_A",
                            "hosm_u_max_A", "hosm_W", "hosm_lambda", "sgn_k_A", "ppi_KPP_per_s"})
      QVERIFY2(check_param(spec_of(key), 0.0) == ParamCheck::below_min, key);
  }

  void slidingVariableIsMeasuredMinusReference() {
    // theta_err = 0.3 - 0.1 = 0.2, omega_err = 2 - 0.5 = 1.5.
    const PositionControllerIn in{0.1, 0.5, 0.3, 2.0};
    const ControllerGains g{};
    // Each controller's s uses the beta of its registry entry, a gain the controller itself owns.
    for (const auto& c : kControllers) {
      PositionControllerState st;
      const auto out = position_controller_step(c.kind, g, st, in, 1e-3);
      QVERIFY2(near(out.s_rad_per_s, 1.5 + static_cast<double>(g.*c.beta) * 0.2), c.name);
      for (std::size_t row = 0; row < controller_gain_table().size(); ++row) {
        const auto& r = controller_gain_table()[row];
        if (r.field == c.beta || r.field == c.bound) QVERIFY2(controller_uses_gain(c.kind, row), r.spec.key);
      }
    }
    {
      PositionControllerState st;  // and the paper's: beta_hosm = 1, beta_slot = 10, PPI's KPP = 100
      QVERIFY(near(position_controller_step(ControllerKind::hosm, g, st, in, 1e-3).s_rad_per_s, 1.5 + 0.2));
      QVERIFY(
          near(position_controller_step(ControllerKind::slotine, g, st, in, 1e-3).s_rad_per_s, 1.5 + 2.0));
      QVERIFY(near(position_controller_step(ControllerKind::ppi, g, st, in, 1e-3).s_rad_per_s, 1.5 + 20.0));
    }
    // Ahead of the reference: every first-order law pushes back with negative current.
    PositionControllerState st;
    QCOMPARE(position_controller_step(ControllerKind::sgn, g, st, in, 1e-3).i_qse_ref_A, -9.0);
  }

  void ppiSpeedErrorIsMinusSWithFeedForward() {
    // theta_ref = 0.01, theta = 0, omega_ref = 0.3, omega = 0.5, KPP = 100:
    // s = (0.5 - 0.3) + 100*(0 - 0.01) = -0.8; with ff omega* - omega = 1 + 0.3 - 0.5 = 0.8 = -s.
    ControllerGains g{};
    g.ppi_speed_ff = 1.0;
    PositionControllerState st;
    const auto out = position_controller_step(ControllerKind::ppi, g, st, {0.01, 0.3, 0.0, 0.5}, 1e-3);
    QVERIFY(near(out.s_rad_per_s, -0.8));
    // i = KPS*e + KIS*(e*dt) = 6*0.8 + 50*0.8e-3 = 4.84
    QVERIFY(near(out.i_qse_ref_A, 4.84));
    QVERIFY(near(st.ppi_integral_rad, 0.8e-3));
    // Without ff (the paper): e = 1 - 0.5 = 0.5, i = 3 + 50*0.5e-3 = 3.025
    g.ppi_speed_ff = 0.0;
    reset(st);
    QVERIFY(
        near(position_controller_step(ControllerKind::ppi, g, st, {0.01, 0.3, 0.0, 0.5}, 1e-3).i_qse_ref_A,
             3.025));
  }

  void signumLaw() {
    const ControllerGains g{};
    PositionControllerState st;
    QCOMPARE(step_at_s(ControllerKind::sgn, g, st, 0.3).i_qse_ref_A, -9.0);
    QCOMPARE(step_at_s(ControllerKind::sgn, g, st, -1e-9).i_qse_ref_A, 9.0);
    const auto zero = step_at_s(ControllerKind::sgn, g, st, 0.0);  // sgn(0) = 0 (eq. 13)
    QCOMPARE(zero.i_qse_ref_A, 0.0);
    QVERIFY(!zero.saturated);
  }

  void slotineLaw() {
    const ControllerGains g{};  // k = 9 A, phi = 0.8 rad/s
    PositionControllerState st;
    QVERIFY(near(step_at_s(ControllerKind::slotine, g, st, 0.4).i_qse_ref_A, -4.5));   // -9*0.5
    QVERIFY(near(step_at_s(ControllerKind::slotine, g, st, -0.2).i_qse_ref_A, 2.25));  // -9*(-0.25)
    QCOMPARE(step_at_s(ControllerKind::slotine, g, st, 2.0).i_qse_ref_A, -9.0);        // sat = 1
    QCOMPARE(step_at_s(ControllerKind::slotine, g, st, -50.0).i_qse_ref_A, 9.0);
    QCOMPARE(step_at_s(ControllerKind::slotine, g, st, 0.0).i_qse_ref_A, 0.0);
  }

  void tanhLaw() {
    ControllerGains g{};  // k = 9 A, phi = 0.1 rad/s
    PositionControllerState st;
    QVERIFY(near(step_at_s(ControllerKind::tanh_sgn, g, st, 0.1).i_qse_ref_A, -9.0 * std::tanh(1.0)));
    QVERIFY(near(step_at_s(ControllerKind::tanh_sgn, g, st, -0.05).i_qse_ref_A, 9.0 * std::tanh(0.5)));
    QCOMPARE(step_at_s(ControllerKind::tanh_sgn, g, st, 0.0).i_qse_ref_A, 0.0);
    // Smooth: the slope at s = 0 is k/phi = 90 A per rad/s, and far out it is the signum law's -k.
    QVERIFY(near(step_at_s(ControllerKind::tanh_sgn, g, st, 1e-6).i_qse_ref_A, -90.0 * 1e-6));
    const auto far = step_at_s(ControllerKind::tanh_sgn, g, st, 50.0);
    QVERIFY(near(far.i_qse_ref_A, -9.0) && !far.saturated);
    QCOMPARE(QString(controller_name(ControllerKind::tanh_sgn)), QString("tanh"));
  }

  void sigmoidLaw() {
    const ControllerGains g{};  // k = 9 A, delta = 0.05 rad/s
    PositionControllerState st;
    QVERIFY(near(step_at_s(ControllerKind::sigmoid, g, st, 0.05).i_qse_ref_A, -4.5));  // -9*0.05/0.1
    QVERIFY(near(step_at_s(ControllerKind::sigmoid, g, st, -0.45).i_qse_ref_A, 8.1));  // 9*0.45/0.5
    QCOMPARE(step_at_s(ControllerKind::sigmoid, g, st, 0.0).i_qse_ref_A, 0.0);
  }

  void reachingLaw() {
    const ControllerGains g{};  // K_L = 5 A s/rad, U = 1 A
    PositionControllerState st;
    QVERIFY(near(step_at_s(ControllerKind::reaching_law, g, st, 0.5).i_qse_ref_A, -3.5));   // -(2.5 + 1)
    QVERIFY(near(step_at_s(ControllerKind::reaching_law, g, st, -2.0).i_qse_ref_A, 11.0));  // -(-10 - 1)
    QCOMPARE(step_at_s(ControllerKind::reaching_law, g, st, 0.0).i_qse_ref_A, 0.0);
    const auto big = step_at_s(ControllerKind::reaching_law, g, st, 4.0);  // -(20 + 1) = -21 -> -15
    QCOMPARE(big.i_qse_ref_A, -15.0);
    QVERIFY(big.saturated);
  }

  void currentLimitAppliesToEveryLaw() {
    ControllerGains g{};
    g.i_q_limit_A = 5.0;   // below every 9 A gain
    g.hosm_lambda = 10.0;  // s = 4.5: u2 = -10*sqrt(4.5) = -21.2 -> 9*(-21.2) A
    for (const ControllerKind kind : kAllControllerKinds) {
      PositionControllerState st;
      st.lpf_y_A = -9.0;  // the filtered law starts settled at -k
      // theta = 0.5 rad ahead: the PPI command is 6*(100*(-0.5) - 4) = -324 A.
      const auto out = position_controller_step(kind, g, st, {0.0, 0.0, 0.5, 4.0}, 1e-3);
      QVERIFY2(out.i_qse_ref_A == -5.0 && out.saturated, controller_name(kind));
      const auto neg = position_controller_step(kind, g, st, {0.0, 0.0, -0.5, -4.0}, 1e-3);
      QVERIFY2(neg.i_qse_ref_A <= 5.0 && neg.i_qse_ref_A >= -5.0, controller_name(kind));
    }
  }

  void superTwistingEq7() {
    ControllerGains g{};  // W = 8, lambda = 0.1, rho = 0.5, u_max = 9 A
    PositionControllerState st;
    // s = 0.25: u2 = -0.1*0.5 = -0.05, u = 0 - 0.05; |u| <= 1 so du1/dt = -8.
    auto out = step_at_s(ControllerKind::hosm, g, st, 0.25, 1e-3);
    QVERIFY(near(out.i_qse_ref_A, -0.45));
    QVERIFY(near(st.hosm_u1, -8e-3));
    out = step_at_s(ControllerKind::hosm, g, st, 0.25, 1e-3);
    QVERIFY(near(out.i_qse_ref_A, 9.0 * (-8e-3 - 0.05)));
    QVERIFY(near(st.hosm_u1, -16e-3));
    // s = 0: u2 = 0 and sgn(0) = 0, so u1 holds.
    out = step_at_s(ControllerKind::hosm, g, st, 0.0, 1e-3);
    QVERIFY(near(out.i_qse_ref_A, 9.0 * -16e-3));
    QVERIFY(near(st.hosm_u1, -16e-3));
    // rho = 1 makes u2 linear: s = -0.3 -> u2 = +0.03.
    g.hosm_rho = 1.0;
    reset(st);
    QVERIFY(near(step_at_s(ControllerKind::hosm, g, st, -0.3, 1e-3).i_qse_ref_A, 9.0 * 0.03));
  }

  void superTwistingUAboveOneClauseAndEq12() {
    ControllerGains g{};
    PositionControllerState st;
    // u1 = 1.5, s = 0.04: u2 = -0.1*0.2 = -0.02, u = 1.48 > 1.
    st.hosm_u1 = 1.5;
    auto out = step_at_s(ControllerKind::hosm, g, st, 0.04, 1e-3);
    QVERIFY(near(out.i_qse_ref_A, 9.0 * 1.48));
    QVERIFY(near(st.hosm_u1, 1.5 - 1.48e-3));  // eq. 7: du1/dt = -u
    g.hosm_form = 1.0;
    st.hosm_u1 = 1.5;
    out = step_at_s(ControllerKind::hosm, g, st, 0.04, 1e-3);
    QVERIFY(near(out.i_qse_ref_A, 9.0 * 1.48));
    QVERIFY(near(st.hosm_u1, 1.5 - 8e-3));  // eq. 12: du1/dt = -W*sgn(s) regardless

    // Held at s = 0.04 for 10 s: eq. 7 keeps |u| at 1 (within one Euler step of W*dt), eq. 12 winds
    // u1 down to -W*10 s = -80.
    g.hosm_form = 0.0;
    reset(st);
    for (int k = 0; k < 10000; ++k) out = step_at_s(ControllerKind::hosm, g, st, 0.04, 1e-3);
    QVERIFY(std::abs(out.i_qse_ref_A / 9.0 + 1.0) <= 8e-3 + 1e-12);
    QVERIFY(!out.saturated);
    g.hosm_form = 1.0;
    reset(st);
    for (int k = 0; k < 10000; ++k) out = step_at_s(ControllerKind::hosm, g, st, 0.04, 1e-3);
    QVERIFY(near(st.hosm_u1, -80.0, 1e-9));
    QCOMPARE(out.i_qse_ref_A, -15.0);
    QVERIFY(out.saturated);
  }

  void superTwistingS0Clause() {
    ControllerGains g{};
    PositionControllerState st;
    // s = 4 with s0 = inf: u2 = -0.1*2 = -0.2; with s0 = 0.25: -0.1*0.5 = -0.05.
    QVERIFY(near(step_at_s(ControllerKind::hosm, g, st, 4.0, 0.0).i_qse_ref_A, -1.8));
    g.hosm_s0_rad_per_s = 0.25;
    QVERIFY(near(step_at_s(ControllerKind::hosm, g, st, 4.0, 0.0).i_qse_ref_A, -0.45));
    QVERIFY(near(step_at_s(ControllerKind::hosm, g, st, -4.0, 0.0).i_qse_ref_A, 0.45));
    // Inside s0 the clause does not act: s = 0.16 -> u2 = -0.1*0.4.
    QVERIFY(near(step_at_s(ControllerKind::hosm, g, st, 0.16, 0.0).i_qse_ref_A, -0.36));
    QCOMPARE(st.hosm_u1, 0.0);  // dt = 0: no integration
  }

  void ppiAntiWindup() {
    ControllerGains g{};
    g.ppi_KPS_A_s_per_rad = 0.12;  // P part 1.2 A at e = 10 rad/s, so the integral drives saturation
    PositionControllerState st;
    const double dt = 1e-3;
    // theta_ref = 0.1, theta = 0, omega = 0: e = 100*0.1 = 10 rad/s for 2 s. A free integral would
    // reach 20 rad (1000 A); conditional integration stops where 1.2 + 50*I would pass 15 A, i.e.
    // I <= 13.8/50 = 0.276 rad, and at most one increment (e*dt = 0.01 rad) below.
    PositionControllerOut out{};
    for (int k = 0; k < 2000; ++k)
      out = position_controller_step(ControllerKind::ppi, g, st, {0.1, 0.0, 0.0, 0.0}, dt);
    QVERIFY(st.ppi_integral_rad <= 0.276 && st.ppi_integral_rad >= 0.276 - 0.01);
    QVERIFY(out.i_qse_ref_A <= 15.0 && out.i_qse_ref_A >= 14.5);
    // Pushed harder (e = 100 rad/s, P part 12 A): saturated, and the integral does not move.
    const double held = st.ppi_integral_rad;
    for (int k = 0; k < 1000; ++k)
      out = position_controller_step(ControllerKind::ppi, g, st, {1.0, 0.0, 0.0, 0.0}, dt);
    QCOMPARE(st.ppi_integral_rad, held);
    QCOMPARE(out.i_qse_ref_A, 15.0);
    QVERIFY(out.saturated);
    // The error reverses (e = -10): the first step already leaves saturation and unwinds by 0.01 rad.
    out = position_controller_step(ControllerKind::ppi, g, st, {-0.1, 0.0, 0.0, 0.0}, dt);
    QVERIFY(!out.saturated);
    QVERIFY(near(st.ppi_integral_rad, held - 0.01));
    QVERIFY(near(out.i_qse_ref_A, -1.2 + 50.0 * (held - 0.01)));
    double prev = st.ppi_integral_rad;
    for (int k = 0; k < 20; ++k) {
      position_controller_step(ControllerKind::ppi, g, st, {-0.1, 0.0, 0.0, 0.0}, dt);
      QVERIFY(st.ppi_integral_rad < prev);
      prev = st.ppi_integral_rad;
    }
    // And it stops symmetrically on the negative side: I >= -(15 - 1.2)/50.
    for (int k = 0; k < 2000; ++k)
      out = position_controller_step(ControllerKind::ppi, g, st, {-0.1, 0.0, 0.0, 0.0}, dt);
    QVERIFY(st.ppi_integral_rad >= -0.276 && st.ppi_integral_rad <= -0.276 + 0.01);
  }

  void lpfStepResponse() {
    const ControllerGains g{};  // k = 9 A, f_c = 50 Hz
    const double tau_s = 1.0 / (2.0 * std::numbers::pi * 50.0);
    for (const double dt : {1e-4, 2e-4}) {
      PositionControllerState st;
      PositionControllerOut out{};
      // s > 0 held: the target is -9 A and y_n = -9*(1 - exp(-n*dt/tau)) exactly (ZOH filter).
      for (int n = 1; n <= 200; ++n) {
        out = step_at_s(ControllerKind::lpf_sgn, g, st, 0.1, dt);
        QVERIFY(near(out.i_qse_ref_A, -9.0 * (1.0 - std::exp(-n * dt / tau_s)), 1e-9));
      }
    }
    // Sanity against the continuous filter: one time constant gives 63.2 % of the step.
    PositionControllerState st;
    PositionControllerOut out{};
    const int n_tau = static_cast<int>(std::lround(tau_s / 1e-6));
    for (int n = 0; n < n_tau; ++n) out = step_at_s(ControllerKind::lpf_sgn, g, st, 0.1, 1e-6);
    QVERIFY(std::abs(out.i_qse_ref_A / -9.0 - 0.632) < 1e-3);
    // s = 0 afterwards: the target is 0 and it decays from there.
    const double y0 = st.lpf_y_A;
    out = step_at_s(ControllerKind::lpf_sgn, g, st, 0.0, 1e-4);
    QVERIFY(near(out.i_qse_ref_A, y0 * std::exp(-1e-4 / tau_s), 1e-12));
  }

  void resetAndBadInputs() {
    const ControllerGains g{};
    PositionControllerState st;
    step_at_s(ControllerKind::hosm, g, st, 1.0);
    position_controller_step(ControllerKind::ppi, g, st, {0.01, 0.0, 0.0, 0.0}, 1e-3);
    step_at_s(ControllerKind::lpf_sgn, g, st, 1.0);
    QVERIFY(st.hosm_u1 != 0.0 && st.ppi_integral_rad != 0.0 && st.lpf_y_A != 0.0);
    // A NaN or infinite measurement: 0 A, flagged, and no state moves (none is poisoned).
    const PositionControllerState before = st;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (const ControllerKind kind : kAllControllerKinds) {
      for (const PositionControllerIn bad :
           {PositionControllerIn{0.0, 0.0, nan, 0.0}, PositionControllerIn{0.0, 0.0, 0.0, inf},
            PositionControllerIn{nan, 0.0, 0.0, 0.0}}) {
        const auto out = position_controller_step(kind, g, st, bad, 1e-3);
        QVERIFY2(out.i_qse_ref_A == 0.0 && out.saturated, controller_name(kind));
      }
    }
    QVERIFY(st.hosm_u1 == before.hosm_u1 && st.ppi_integral_rad == before.ppi_integral_rad &&
            st.lpf_y_A == before.lpf_y_A);
    reset(st);
    QVERIFY(st.hosm_u1 == 0.0 && st.ppi_integral_rad == 0.0 && st.lpf_y_A == 0.0);
  }
};

QTEST_APPLESS_MAIN(TestControllers)
#include "test_controllers.moc"
