// `smc-sim bench`: wall time of model runs, median of N (figures, not pass/fail).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "app/cli.h"
#include "model/experiments.h"

namespace smc::app {
namespace {

struct BenchOptions {
  int runs = 11;
  double duration_s = 1.0;
  double step_us = 10.0;
};

int run_bench(const BenchOptions& o) {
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
  std::printf("dol %.3g s simulated, RK4 h = %.3g us, %d runs: median %.2f ms wall (min %.2f, max %.2f), "
              "%.0fx real time, %.1f ns per step  [checksum %.6g]\n",
              o.duration_s, o.step_us, o.runs, median * 1e3, wall.front() * 1e3, wall.back() * 1e3,
              o.duration_s / median, median / steps * 1e9, sink_guard);
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<BenchOptions>();
  auto* cmd = app.add_subcommand("bench", "Time model runs (median of N) and print the figures");
  cmd->add_option("--runs", o->runs, "Number of timed runs")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--duration", o->duration_s, "Simulated time of the DOL start [s]")
      ->check(CLI::Range(1e-3, 100.0))->capture_default_str();
  cmd->add_option("--step-us", o->step_us, "RK4 step [us]")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->callback([o, &runner] { runner = [o] { return run_bench(*o); }; });
}

}  // namespace smc::app
