// `smc-sim tune SPEC.json --out DIR [--jobs N]`: automatic gain tuning (model/tune.h). Progress on
// stderr as it goes; DIR/tune.json (the spec, best gains, cost history, counts, wall time, the start
// and the tuned gains judged side by side) and DIR/history.csv (every evaluation); at the end the tuned
// gains, their metrics beside the scenario's own (the paper's) gains, and the eq. 8 check for them.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/cli.h"
#include "io/file.h"
#include "model/metrics.h"
#include "model/tune.h"
#include "model/worker_pool.h"

namespace smc::app {
namespace {

struct TuneOptions {
  std::string spec;
  std::string out_dir;
  unsigned jobs = 0;
};

void print_comparison(const model::TuneSpec& spec, const model::TuneResult& r) {
  const char* ctl = control::controller_name(spec.base.controller);
  std::printf("\ntuned %s gains (%zu gains, %ld evaluations, %.3g s):\n", ctl, spec.gains.size(),
              static_cast<long>(r.history.size()), r.wall_s);
  std::printf("  %-22s %14s %14s   %s\n", "gain", "scenario's", "tuned", "bounds");
  const auto table = control::controller_gain_table();
  for (std::size_t i = 0; i < spec.gains.size(); ++i) {
    const auto& g = spec.gains[i];
    std::printf("  %-22s %14.6g %14.6g   [%g, %g] %s %s\n", g.key(), r.reference.gains[i], r.tuned.gains[i],
                g.min, g.max, g.log ? "log" : "linear", table[g.row].spec.unit);
  }
  std::printf("\n  %-32s %14s %14s\n", "on the scenario's plant", "scenario's", "tuned");
  const auto draws = static_cast<long>(spec.robust.draws);
  const std::string cost_label =
      spec.uncertainty && draws > 0 ? "cost (over the " + std::to_string(draws) + " tuning draws)" : "cost";
  std::printf("  %-32s %14.6g %14.6g\n", cost_label.c_str(), r.reference.cost, r.tuned.cost);
  for (const auto& f : model::kMetricFields)
    std::printf("  %-32s %14.6g %14.6g\n", f.key, r.reference.nominal.metrics.*(f.field),
                r.tuned.nominal.metrics.*(f.field));
  const auto verdict = [](const model::RunReport& rep) {
    return rep.outcome.fault ? "DIVERGED" : rep.verdict.empty() ? "tracked" : "LOST";
  };
  std::printf("  %-32s %14s %14s\n", "verdict", verdict(r.reference.nominal), verdict(r.tuned.nominal));
  for (const auto* c : {&r.reference, &r.tuned})
    if (!c->nominal.verdict.empty())
      std::printf("  %s: %s\n", c == &r.reference ? "scenario's" : "tuned", c->nominal.verdict.c_str());
  if (r.tuned.held_out.draws > 0) {
    const auto& a = r.reference.held_out;
    const auto& b = r.tuned.held_out;
    std::printf("\n  %-32s %14s %14s\n", "held-out draws", "scenario's", "tuned");
    std::printf("  %-32s %14zu %14zu\n", "draws (never tuned on)", a.draws, b.draws);
    std::printf("  %-32s %14.6g %14.6g\n", "cost (robust aggregate)", a.cost, b.cost);
    std::printf("  %-32s %14.6g %14.6g\n", "mean cost", a.mean_cost, b.mean_cost);
    std::printf("  %-32s %14.6g %14.6g\n", "worst cost", a.worst_cost, b.worst_cost);
    std::printf("  %-32s %14zu %14zu\n", "worst draw (m)", a.worst_draw, b.worst_draw);
    std::printf("  %-32s %13.1f%% %13.1f%%\n", "tracked", 100 * a.tracked_fraction, 100 * b.tracked_fraction);
    for (std::size_t i = 0; i < std::size(model::kMetricFields); ++i) {
      const std::string key = model::kMetricFields[i].key;
      std::printf("  %-32s %14.6g %14.6g\n", (key + " median").c_str(), a.metric_median[i],
                  b.metric_median[i]);
      std::printf("  %-32s %14.6g %14.6g\n", (key + " worst").c_str(), a.metric_worst[i], b.metric_worst[i]);
    }
  }
  if (r.tuned.cost < r.reference.cost)
    std::printf("\nthe tuned gains cost %.4g, %.1f %% less than the scenario's own (%.4g)\n", r.tuned.cost,
                100.0 * (1.0 - r.tuned.cost / r.reference.cost), r.reference.cost);
  else
    std::printf("\nthe tuned gains do not beat the scenario's own on this cost (%.4g vs %.4g)\n",
                r.tuned.cost, r.reference.cost);
  if (spec.base.controller == control::ControllerKind::hosm) {
    std::printf("\neq. 8 check of the tuned gains:\n");
    print_eq8_check(model::scenario_with_gains(spec, r.tuned.gains), 0.1);
  }
}

int run_tune(const TuneOptions& o) {
  auto loaded = model::load_tune_spec_file(o.spec);
  if (auto* e = std::get_if<std::string>(&loaded)) {
    std::cerr << "error: " << *e << "\n";
    return 2;
  }
  const auto& spec = std::get<model::TuneSpec>(loaded);
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) {
    std::cerr << "error: cannot create '" << o.out_dir << "': " << ec.message() << "\n";
    return 1;
  }
  model::WorkerPool pool(o.jobs);
  std::fprintf(stderr, "tune '%s': %zu gains of %s, budget %g evaluations, %u jobs\n", spec.name.c_str(),
               spec.gains.size(), control::controller_name(spec.base.controller),
               spec.optimizer.max_evaluations, pool.jobs());
  // A line about twice a second (and the last one): a terminal overwrites it in place.
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  auto last = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  model::TuneProgress latest{"", 0, NAN, NAN, nullptr};
  const auto show = [&](const model::TuneProgress& p) {
    if (std::isnan(p.sigma))
      std::fprintf(stderr, "%s%s: %ld evaluations, best cost %.6g%s", tty ? "\r" : "", p.phase, p.evaluations,
                   p.best_cost, tty ? "   " : "\n");
    else
      std::fprintf(stderr, "%s%s: %ld evaluations, best cost %.6g, sigma %.3g%s", tty ? "\r" : "", p.phase,
                   p.evaluations, p.best_cost, p.sigma, tty ? "   " : "\n");
  };
  const auto result = model::run_tuning(spec, pool, [&](const model::TuneProgress& p) {
    latest = p;
    const auto now = std::chrono::steady_clock::now();
    if (now - last < std::chrono::milliseconds(500)) return;
    last = now;
    show(p);
  });
  show(latest);
  if (tty) std::fputc('\n', stderr);
  std::fprintf(stderr,
               "CMA-ES: first run stopped on %s after %ld evaluations; %ld restarts; %ld evaluations in all "
               "(best %.6g); %s\n",
               model::cmaes_stop_name(result.stop), result.evaluations_to_stop, result.restarts,
               result.cma_evaluations, result.cma_best_cost, result.polish_note.c_str());

  const auto dir = std::filesystem::path(o.out_dir);
  for (const auto& [name, text] :
       {std::pair{"tune.json", model::tune_result_json(spec, result, kProjectVersion)},
        std::pair{"history.csv", model::tune_history_csv(spec, result)}}) {
    if (auto e = io::write_file_atomic(dir / name, text); !e.empty()) {
      std::cerr << "error: " << e << "\n";
      return 1;
    }
  }
  print_comparison(spec, result);
  return 0;
}

}  // namespace

void add_tune_command(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<TuneOptions>();
  auto* cmd = app.add_subcommand(
      "tune",
      "Tune a controller's gains (CMA-ES, then an optional BOBYQA polish); writes DIR/tune.json and "
      "DIR/history.csv (spec format: smc-sim schema --tune)");
  cmd->add_option("spec", o->spec, "Tuning spec (JSON)")->required();
  cmd->add_option("--out", o->out_dir, "Output directory")->required();
  cmd->add_option("--jobs", o->jobs, "Worker threads (0: every core); the result does not depend on it")
      ->capture_default_str();
  cmd->callback([o, &runner] { runner = [o] { return run_tune(*o); }; });
}

}  // namespace smc::app
