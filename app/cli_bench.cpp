// `smc-sim bench`: wall time of model runs, median of N (figures, not pass/fail).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "app/cli.h"
#include "model/experiments.h"
#include "model/runner.h"
#include "model/sinks.h"

namespace smc::app {
namespace {

struct BenchOptions {
  std::string what = "paper";
  int runs = 11;
  double duration_s = 1.0;
  double step_us = 10.0;
};

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The paper run (2 s, all loops) at default fidelity and with the PWM inverter; accuracy against
// the same scenario integrated by RK4 at 1 us.
int run_paper_bench(const BenchOptions& o) {
  struct Mode {
    const char* name;
    model::Scenario s;
    int runs;
  };
  model::Scenario exact = model::paper_scenario();
  model::Scenario pwm = exact;
  pwm.inverter.mode = static_cast<double>(model::InverterMode::pwm);
  pwm.inverter.dead_time_s = 0;
  pwm.sim.rk4_step_s = 2e-6;
  model::Scenario rk4 = exact;
  rk4.sim.integration = static_cast<double>(model::PlantIntegration::rk4);
  rk4.sim.rk4_step_s = 1e-6;
  Mode modes[] = {{"default (exact discretisation)", exact, o.runs},
                  {"high fidelity (SVPWM, RK4 <= 2 us)", pwm, std::max(1, o.runs / 5)},
                  {"reference (average inverter, RK4 1 us)", rk4, std::max(1, o.runs / 5)}};
  std::vector<model::Sample> traces[3];
  for (int m = 0; m < 3; ++m) {
    std::vector<double> wall;
    for (int k = 0; k < modes[m].runs; ++k) {
      model::RecorderSink rec;
      const auto r = model::run_scenario(modes[m].s, k == 0 ? &rec : nullptr);
      if (k == 0) traces[m] = std::move(rec.samples);
      wall.push_back(r.wall_s);
    }
    const double first = wall.front();
    const double med = median_of(wall);
    const double sim_s = modes[m].s.sim.duration_s;
    std::printf(
        "paper run, %s: %d runs, median %.3f ms wall per %.3g s run, %.0fx real time (first run %.3f ms)\n",
        modes[m].name, modes[m].runs, med * 1e3, sim_s, sim_s / med, first * 1e3);
  }
  double err = 0, err_pwm = 0;
  for (std::size_t k = 0; k < traces[0].size() && k < traces[2].size(); ++k)
    err = std::max(err, std::abs(traces[0][k].theta_true_rad - traces[2][k].theta_true_rad));
  for (std::size_t k = 0; k < traces[1].size() && k < traces[2].size(); ++k)
    err_pwm = std::max(err_pwm, std::abs(traces[1][k].theta_true_rad - traces[2][k].theta_true_rad));
  std::printf(
      "max |theta(default) - theta(RK4 1 us)| = %.3g rad; PWM mode differs from the average model by "
      "%.3g rad\n",
      err, err_pwm);
  return 0;
}

int run_bench(const BenchOptions& o) {
  if (o.what == "paper") return run_paper_bench(o);
  const model::PlantParams p;
  model::DolSettings s;
  s.duration_s = o.duration_s;
  s.integrator.max_step_s = o.step_us * 1e-6;
  std::vector<double> wall;
  double sink_guard = 0.0;  // keeps the samples observable so the run is not optimised away
  for (int k = 0; k < o.runs; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto res = model::run_dol(p, s, [&](const model::DolSample& x) { sink_guard += x.T_e_N_m; });
    const auto t1 = std::chrono::steady_clock::now();
    if (std::holds_alternative<model::SimFault>(res)) {
      std::fprintf(stderr, "error: %s\n", std::get<model::SimFault>(res).message.c_str());
      return 3;
    }
    wall.push_back(std::chrono::duration<double>(t1 - t0).count());
  }
  std::sort(wall.begin(), wall.end());
  const double median = wall[wall.size() / 2];
  const double steps = o.duration_s / s.integrator.max_step_s;
  std::printf(
      "dol %.3g s simulated, RK4 h = %.3g us, %d runs: median %.2f ms wall (min %.2f, max %.2f), "
      "%.0fx real time, %.1f ns per step  [checksum %.6g]\n",
      o.duration_s, o.step_us, o.runs, median * 1e3, wall.front() * 1e3, wall.back() * 1e3,
      o.duration_s / median, median / steps * 1e9, sink_guard);
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<BenchOptions>();
  auto* cmd = app.add_subcommand("bench", "Time model runs (median of N) and print the figures");
  cmd->add_option("what", o->what, "paper: the closed-loop paper run; dol: a direct-on-line start")
      ->check(CLI::IsMember({"paper", "dol"}))
      ->capture_default_str();
  cmd->add_option("--runs", o->runs, "Number of timed runs")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--duration", o->duration_s, "Simulated time of the DOL start [s]")
      ->check(CLI::Range(1e-3, 100.0))
      ->capture_default_str();
  cmd->add_option("--step-us", o->step_us, "RK4 step [us]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->callback([o, &runner] { runner = [o] { return run_bench(*o); }; });
}

}  // namespace smc::app
