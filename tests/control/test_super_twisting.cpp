// The super-twisting law (eq. 7) closed around a perturbed first-order plant, and the eq. 8 gain
// checker. Plant: s' = h(t) + g(t)*u with
//   h(t) = a*sin(w*t) + c,   g(t) = 1 + gA*sin(gw*t)  in [Gamma_m, Gamma_M] = [0.8, 1.2],
// so s'' = h' + g' u + g u' and |phi| = |h' + g' u| <= a*w + gA*gw*|u|_max = Phi. Near the sliding
// set eq. 7 keeps |u| <= 1 (equivalent control |h/g| <= 0.5/0.8 = 0.625); Phi is taken with
// |u| <= 2 for margin, and the simulation checks that bound once the reaching phase is over.
// The controller's own step runs at dt = 10 us; the plant is integrated exactly over each sample
// with u held (zero-order hold), so no integrator error enters.
#include <QTest>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "control/gain_check.h"
#include "control/position_controller.h"

using namespace smc::control;

namespace {

constexpr double a = 0.3, w = 2.0, c = 0.2, gA = 0.2, gw = 0.5;
constexpr double kUBound = 2.0;
constexpr double kPhi = a * w + gA * gw * kUBound;  // 0.8
constexpr SuperTwistingBounds kBounds{kPhi, 1.0 - gA, 1.0 + gA};
constexpr double kDt = 1e-5;
constexpr double kWindow_s = 10.0;
constexpr double kSTol = 1e-3, kSdotTol = 0.05;

struct RunResult {
  double t_conv_s;       ///< last time the state was outside the neighbourhood (window end: never settled)
  double late_max_sdot;  ///< max |s'| over the last second
  double max_u_after_reach;
};

RunResult run(double W, double lambda, double s_init) {
  ControllerGains gains{};
  gains.hosm_W = W;
  gains.hosm_lambda = lambda;
  gains.hosm_rho = 0.5;
  gains.hosm_u_max_A = 1.0;  // i*_qse in A equals u
  gains.i_q_limit_A = 100.0;
  PositionControllerState st;
  double s = s_init;
  RunResult r{0.0, 0.0, 0.0};
  bool reached = false;
  const long n = std::lround(kWindow_s / kDt);
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * kDt;
    // theta = theta_ref = 0, omega_ref = 0: the controller's s is the plant's s.
    const auto out = position_controller_step(ControllerKind::hosm, gains, st, {0.0, 0.0, 0.0, s}, kDt);
    const double u = out.i_qse_ref_A;
    const double sdot = a * std::sin(w * t) + c + (1.0 + gA * std::sin(gw * t)) * u;
    if (std::abs(s) >= kSTol || std::abs(sdot) >= kSdotTol) r.t_conv_s = t + kDt;
    if (std::abs(u) <= 1.0) reached = true;
    if (reached) r.max_u_after_reach = std::max(r.max_u_after_reach, std::abs(u));
    if (t >= kWindow_s - 1.0) r.late_max_sdot = std::max(r.late_max_sdot, std::abs(sdot));
    // Exact integrals over [t, t + dt]: cos(x0) - cos(x1) = 2 sin((x0 + x1)/2) sin((x1 - x0)/2).
    const double tm = t + 0.5 * kDt;
    const double int_h = 2.0 * a / w * std::sin(w * tm) * std::sin(0.5 * w * kDt) + c * kDt;
    const double int_g = kDt + 2.0 * gA / gw * std::sin(gw * tm) * std::sin(0.5 * gw * kDt);
    s += int_h + u * int_g;
  }
  return r;
}

bool near(double x, double y, double tol) {
  return std::abs(x - y) <= tol;
}

}  // namespace

class TestSuperTwisting : public QObject {
  Q_OBJECT
 private slots:
  void checkerAgainstHandNumbers() {
    // Phi = 0.8, Gamma = [0.8, 1.2], W = 4: W_min = 0.8/0.8 = 1;
    // lambda_min^2 = 4*0.8*1.2*(4 + 0.8) / (0.8^3*(4 - 0.8)) = 18.432/1.6384 = 11.25.
    auto c = check_super_twisting_gains(4.0, 4.0, 0.5, kBounds);
    QVERIFY(c.ok && c.W_ok && c.lambda_ok && c.rho_ok);
    QCOMPARE(c.reason, GainCheckReason::ok);
    QVERIFY(near(c.W_min, 1.0, 1e-12));
    QVERIFY(near(c.lambda_min, std::sqrt(11.25), 1e-12));
    // Phi = 1, Gamma = 1, W = 3: lambda_min^2 = 4*1*1*4/(1*2) = 8.
    const SuperTwistingBounds unit{1.0, 1.0, 1.0};
    c = check_super_twisting_gains(3.0, 2.83, 0.5, unit);
    QVERIFY(c.ok);
    QVERIFY(near(c.lambda_min, 2.0 * std::sqrt(2.0), 1e-12));
    c = check_super_twisting_gains(3.0, 2.82, 0.5, unit);
    QVERIFY(!c.ok && c.W_ok && !c.lambda_ok && c.rho_ok);
    QCOMPARE(c.reason, GainCheckReason::gains_insufficient);
    // W must be strictly above W_min.
    c = check_super_twisting_gains(1.0, 100.0, 0.5, unit);
    QVERIFY(!c.W_ok && !c.ok);
    QVERIFY(c.lambda_min == std::numeric_limits<double>::infinity());  // W <= Phi
    // Gamma_m = 2 > 1: W = 0.75 passes W > Phi/Gamma_m = 0.5 but the lambda bound needs W > Phi = 1.
    c = check_super_twisting_gains(0.75, 100.0, 0.5, {1.0, 2.0, 2.0});
    QVERIFY(c.W_ok && !c.lambda_ok && !c.ok);
    QVERIFY(near(c.W_min, 0.5, 1e-15));
    QVERIFY(std::isinf(c.lambda_min));
    // rho: (0, 0.5].
    QVERIFY(check_super_twisting_gains(4.0, 4.0, 0.3, kBounds).rho_ok);
    QVERIFY(!check_super_twisting_gains(4.0, 4.0, 0.5001, kBounds).rho_ok);
    QVERIFY(!check_super_twisting_gains(4.0, 4.0, 0.5001, kBounds).ok);
    QVERIFY(!check_super_twisting_gains(4.0, 4.0, 0.0, kBounds).rho_ok);
    // Phi = 0 (no perturbation) is valid: any W > 0, lambda > 0.
    c = check_super_twisting_gains(1.0, 0.1, 0.5, {0.0, 1.0, 2.0});
    QVERIFY(c.ok);
    QCOMPARE(c.lambda_min, 0.0);
    QVERIFY(!check_super_twisting_gains(1.0, 0.0, 0.5, {0.0, 1.0, 2.0}).ok);  // lambda = 0 is not a law
    // The paper's defaults W = 8, lambda = 0.1 only hold for a tiny Phi.
    QVERIFY(!check_super_twisting_gains(8.0, 0.1, 0.5, kBounds).ok);
  }

  void checkerRejectsInvalidBounds() {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const struct {
      SuperTwistingBounds b;
      GainCheckReason why;
    } cases[] = {{{1.0, 0.0, 1.0}, GainCheckReason::gamma_not_positive},
                 {{1.0, -1.0, 1.0}, GainCheckReason::gamma_not_positive},
                 {{1.0, 1.0, 0.0}, GainCheckReason::gamma_not_positive},
                 {{1.0, 1.5, 1.0}, GainCheckReason::gamma_m_above_gamma_M},
                 {{-0.1, 1.0, 1.0}, GainCheckReason::phi_negative},
                 {{nan, 1.0, 1.0}, GainCheckReason::bounds_not_finite},
                 {{1.0, 1.0, std::numeric_limits<double>::infinity()}, GainCheckReason::bounds_not_finite}};
    for (const auto& k : cases) {
      const auto c = check_super_twisting_gains(100.0, 100.0, 0.5, k.b);
      QVERIFY(!c.ok && !c.W_ok && !c.lambda_ok);
      QVERIFY(c.rho_ok);  // independent of the bounds
      QCOMPARE(c.reason, k.why);
      QVERIFY(std::isnan(c.W_min) && std::isnan(c.lambda_min));
      QVERIFY(QString(describe(c.reason)).size() > 5);
    }
  }

  void convergesWhenEq8Holds() {
    const double W = 4.0, lambda = 4.0;
    const auto check = check_super_twisting_gains(W, lambda, 0.5, kBounds);
    QVERIFY(check.ok);
    for (const double s0 : {-2.0, -0.5, 0.7, 3.0}) {
      const auto r = run(W, lambda, s0);
      std::printf(
          "  eq. 8 holds (W = %g, lambda = %g >= %.3f): s(0) = %+.1f settles (|s| < %g, |s'| < %g) "
          "at t = %.3f s\n",
          W, lambda, check.lambda_min, s0, kSTol, kSdotTol, r.t_conv_s);
      QVERIFY2(r.t_conv_s < kWindow_s - 1.0, "did not settle and stay within the window");
      QVERIFY(r.late_max_sdot < kSdotTol);
      QVERIFY2(r.max_u_after_reach <= kUBound, "the |u| bound assumed in Phi does not hold");
    }
  }

  void doesNotConvergeFarBelowTheLambdaBound() {
    const double W = 4.0;
    const double lambda = 0.01 * check_super_twisting_gains(W, 1.0, 0.5, kBounds).lambda_min;
    QVERIFY(!check_super_twisting_gains(W, lambda, 0.5, kBounds).ok);
    for (const double s0 : {-2.0, -0.5, 0.7, 3.0}) {
      const auto r = run(W, lambda, s0);
      std::printf(
          "  lambda = %.4f (1 %% of lambda_min): s(0) = %+.1f, still outside at t = %.3f s, "
          "max |s'| over the last second %.3f\n",
          lambda, s0, r.t_conv_s, r.late_max_sdot);
      // Eq. 8 is sufficient, not necessary: this case does settle, but only after about 19 s.
      QVERIFY(r.t_conv_s >= kWindow_s - 1.0);
      QVERIFY(r.late_max_sdot > kSdotTol);
    }
  }
};

QTEST_APPLESS_MAIN(TestSuperTwisting)
#include "test_super_twisting.moc"
