// `smc-sim check-gains`: the super-twisting sufficient conditions (eq. 8) for a scenario's gains,
// with the bounds estimated from the model (or entered), and the minimum gains that would satisfy them.
#include <cmath>
#include <cstdio>
#include <memory>

#include "app/cli.h"
#include "app/scenario_args.h"
#include "control/gain_check.h"
#include "model/gain_bounds.h"

namespace smc::app {
namespace {

struct CheckOptions {
  ScenarioArgs scenario;
  double Phi = NAN, Gamma_m = NAN, Gamma_M = NAN;
  double gamma_uncertainty = 0.1;
};

void report(const char* title, double W, double lambda, double rho, const control::SuperTwistingBounds& b) {
  const auto c = control::check_super_twisting_gains(static_cast<control::real_t>(W),
                                                     static_cast<control::real_t>(lambda),
                                                     static_cast<control::real_t>(rho), b);
  std::printf("\n%s: Phi = %.4g, Gamma_m = %.4g, Gamma_M = %.4g\n", title, static_cast<double>(b.Phi),
              static_cast<double>(b.Gamma_m), static_cast<double>(b.Gamma_M));
  if (c.reason != control::GainCheckReason::ok && c.reason != control::GainCheckReason::gains_insufficient) {
    std::printf("  bounds invalid: %s\n", control::describe(c.reason));
    return;
  }
  std::printf("  W = %g       %s  (W > Phi/Gamma_m = %.4g)\n", W, c.W_ok ? "holds" : "FAILS",
              static_cast<double>(c.W_min));
  std::printf("  lambda = %g  %s  (lambda >= %.4g for this W)\n", lambda, c.lambda_ok ? "holds" : "FAILS",
              static_cast<double>(c.lambda_min));
  std::printf("  rho = %g     %s  (0 < rho <= 0.5)\n", rho, c.rho_ok ? "holds" : "FAILS");
  std::printf("  eq. 8 %s\n", c.ok ? "is satisfied" : "is NOT satisfied (it is sufficient, not necessary)");
}

int run_check(const CheckOptions& o) {
  auto s = resolve_scenario(o.scenario);
  if (!s) return 2;
  const auto& g = s->gains;
  const double W = static_cast<double>(g.hosm_W), lambda = static_cast<double>(g.hosm_lambda),
               rho = static_cast<double>(g.hosm_rho);
  std::printf("super-twisting gains of '%s': W = %g, lambda = %g, rho = %g, beta = %g 1/s, u_max = %g A\n",
              s->name.c_str(), W, lambda, rho, static_cast<double>(g.hosm_beta_per_s),
              static_cast<double>(g.hosm_u_max_A));
  if (!std::isnan(o.Phi)) {
    const double Gm = o.Gamma_m, GM = std::isnan(o.Gamma_M) ? o.Gamma_m : o.Gamma_M;
    report("entered bounds", W, lambda, rho,
           {static_cast<control::real_t>(o.Phi), static_cast<control::real_t>(Gm),
            static_cast<control::real_t>(GM)});
    return 0;
  }
  print_eq8_check(*s, o.gamma_uncertainty);
  return 0;
}

}  // namespace

void print_eq8_check(const model::Scenario& s, double gamma_uncertainty) {
  const auto& g = s.gains;
  const double W = static_cast<double>(g.hosm_W), lambda = static_cast<double>(g.hosm_lambda),
               rho = static_cast<double>(g.hosm_rho);
  const auto b = model::estimate_gain_bounds(s, gamma_uncertainty);
  std::printf("model: Kt = %.4g N m/A, gamma = Kt u_max / J = %.4g rad/s^2 per unit u (+-%.0f %%)\n",
              b.Kt_N_m_per_A, b.gamma_nominal, 100 * gamma_uncertainty);
  std::printf(
      "|phi| bound, term by term [rad/s^3]: reference jerk %.4g, beta*alpha_ref %.4g, load rate %.4g, "
      "viscous+windage %.4g, Coulomb+static at reversal %.4g\n",
      b.phi.reference_jerk, b.phi.beta_accel, b.phi.load_rate, b.phi.smooth_friction, b.phi.coulomb_reversal);
  if (b.phi.reference_accel_jump > 0)
    std::printf(
        "note: the reference acceleration jumps by %.4g rad/s^2 (cos1 at t = 0 and T); phi is an impulse "
        "there, which no finite Phi bounds - the smooth reference avoids it\n",
        b.phi.reference_accel_jump);
  const auto Gm = static_cast<control::real_t>(b.Gamma_m), GM = static_cast<control::real_t>(b.Gamma_M);
  report("without the Coulomb/static term", W, lambda, rho,
         {static_cast<control::real_t>(b.phi.without_coulomb()), Gm, GM});
  report("with every term", W, lambda, rho, {static_cast<control::real_t>(b.phi.total()), Gm, GM});
}

void add_check_gains_command(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<CheckOptions>();
  auto* cmd =
      app.add_subcommand("check-gains", "Check the super-twisting gains against eq. 8 for a scenario");
  add_scenario_options(cmd, o->scenario);
  cmd->add_option("--Phi", o->Phi, "Enter the bound on |phi| instead of estimating it [rad/s^3]");
  cmd->add_option("--Gamma-m", o->Gamma_m, "Entered lower bound on gamma")->needs("--Phi");
  cmd->add_option("--Gamma-M", o->Gamma_M, "Entered upper bound on gamma")->needs("--Phi");
  cmd->add_option("--gamma-uncertainty", o->gamma_uncertainty, "Relative band on the model's gamma")
      ->check(CLI::Range(0.0, 0.99))
      ->capture_default_str();
  cmd->callback([o, &runner] { runner = [o] { return run_check(*o); }; });
}

}  // namespace smc::app
