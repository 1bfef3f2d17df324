#include "model/tune.h"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>

#include "io/csv.h"
#include "model/metrics.h"
#include "model/scenario_io.h"
#include "model/sweep.h"
#include "model/worker_pool.h"

namespace smc::model {

namespace {
void set_gains(const TuneSpec& spec, Scenario& s, const std::vector<double>& gains) {
  const auto table = control::controller_gain_table();
  for (std::size_t i = 0; i < spec.gains.size() && i < gains.size(); ++i)
    s.gains.*(table[spec.gains[i].row].field) = static_cast<control::real_t>(gains[i]);
}
}  // namespace

Scenario scenario_with_gains(const TuneSpec& spec, const std::vector<double>& gains) {
  Scenario s = spec.base;
  set_gains(spec, s, gains);
  return s;
}

double run_cost(const TuneSpec& spec, const Scenario& s, const RunReport& r) {
  const double F = spec.cost.failure_cost;
  if (r.outcome.fault || r.outcome.end != RunOutcome::End::completed) {
    const double T = s.sim.duration_s - start_time_s(s);
    const double reached = T > 0 ? std::clamp(r.simulated_s / T, 0.0, 1.0) : 0.0;
    return F * (3.0 - reached);
  }
  double c = 0;
  for (const auto& t : spec.terms) c += t.weight * (r.metrics.*(kMetricFields[t.metric].field));
  const double excess = r.metrics.i_qse_ref_max_A - spec.cost.current_cap_A;
  if (excess > 0) c += spec.cost.cap_penalty_per_A * excess;
  if (!r.verdict.empty()) c += F;
  return std::isfinite(c) ? c : F * 3.0;  // a metric that overflowed counts as the worst failure
}

std::vector<double> gains_at(const TuneSpec& spec, const std::vector<double>& u) {
  std::vector<double> g(spec.gains.size());
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = gain_at(spec.gains[i], i < u.size() ? u[i] : 0.5);
  return g;
}

std::vector<double> gains_coordinates(const TuneSpec& spec, const std::vector<double>& gains) {
  std::vector<double> u(spec.gains.size());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = gain_coordinate(spec.gains[i], gains[i]);
  return u;
}

namespace {
// Draws first .. first + count - 1 of the spec's uncertainty (checked when the spec was read).
std::vector<Scenario> draws_of(const TuneSpec& spec, std::size_t first, std::size_t count) {
  auto r = draw_scenarios(*spec.uncertainty, spec.uncertainty->base, first, count);
  if (auto* e = std::get_if<std::string>(&r)) throw std::runtime_error(*e);
  return std::get<std::vector<Scenario>>(std::move(r));
}
}  // namespace

TuneEvaluator::TuneEvaluator(const TuneSpec& spec, WorkerPool& pool) : spec_(spec), pool_(pool) {
  const auto m = static_cast<std::size_t>(spec.robust.draws);
  if (spec.uncertainty && m > 0)
    plants_ = draws_of(spec, 0, m);
  else
    plants_.push_back(spec.base);
}

double TuneEvaluator::aggregate(const TuneSpec& spec, const double* r, std::size_t m) {
  if (m == 1) return r[0];
  double mean = 0, max = -std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < m; ++j) {
    mean += r[j];
    max = std::max(max, r[j]);
  }
  mean /= static_cast<double>(m);
  double var = 0;
  for (std::size_t j = 0; j < m; ++j) var += (r[j] - mean) * (r[j] - mean);
  return robust_aggregate(spec.robust) == RobustAggregate::worst
             ? max
             : mean + spec.robust.k * std::sqrt(var / static_cast<double>(m));
}

std::vector<double> TuneEvaluator::costs(const std::vector<std::vector<double>>& gains) {
  const std::size_t m = plants_.size(), n = gains.size();
  std::vector<double> per_run(n * m);
  pool_.run(n * m, [&](std::size_t task) {
    const std::size_t c = task / m, j = task % m;
    Scenario s = plants_[j];
    set_gains(spec_, s, gains[c]);
    per_run[task] = run_cost(spec_, s, run_scenario(s));
  });
  runs_ += static_cast<long>(n * m);
  std::vector<double> out(n);
  for (std::size_t c = 0; c < n; ++c) out[c] = aggregate(spec_, &per_run[c * m], m);
  return out;
}

HeldOutCheck check_held_out(const TuneSpec& spec, WorkerPool& pool, const std::vector<double>& gains) {
  HeldOutCheck h;
  const auto count = static_cast<std::size_t>(spec.robust.held_out);
  if (!spec.uncertainty || count == 0) return h;
  auto plants = draws_of(spec, static_cast<std::size_t>(spec.robust.draws), count);
  std::vector<RunReport> reports(count);
  std::vector<double> costs(count);
  pool.run(count, [&](std::size_t j) {
    set_gains(spec, plants[j], gains);
    reports[j] = run_scenario(plants[j]);
    costs[j] = run_cost(spec, plants[j], reports[j]);
  });
  h.draws = count;
  h.cost = TuneEvaluator::aggregate(spec, costs.data(), count);
  double sum = 0;
  std::size_t tracked = 0;
  for (std::size_t j = 0; j < count; ++j) {
    sum += costs[j];
    if (costs[j] > costs[h.worst_draw]) h.worst_draw = j;
    if (!reports[j].outcome.fault && reports[j].verdict.empty()) ++tracked;
  }
  h.mean_cost = sum / static_cast<double>(count);
  h.worst_cost = costs[h.worst_draw];
  h.worst_draw += static_cast<std::size_t>(spec.robust.draws);
  h.tracked_fraction = static_cast<double>(tracked) / static_cast<double>(count);
  std::vector<double> v(count);
  for (const auto& f : kMetricFields) {
    for (std::size_t j = 0; j < count; ++j) v[j] = reports[j].metrics.*(f.field);
    std::sort(v.begin(), v.end());
    h.metric_median.push_back(count % 2 == 1 ? v[count / 2] : 0.5 * (v[count / 2 - 1] + v[count / 2]));
    h.metric_worst.push_back(v.back());
  }
  return h;
}

namespace {

using Clock = std::chrono::steady_clock;

struct Recorder {
  TuneResult& r;
  void add(const char* phase, double cost, std::vector<double> gains) {
    TuneHistoryRow row;
    row.evaluation = static_cast<long>(r.history.size());
    row.phase = phase;
    row.cost = cost;
    row.gains = std::move(gains);
    if (cost < r.best_cost) {
      r.best_cost = cost;
      r.best_gains = row.gains;
      r.best_evaluation = row.evaluation;
    }
    r.history.push_back(std::move(row));
  }
};

// BOBYQA (nlopt) from the CMA-ES best, inside the box; each evaluation one candidate (its draws in
// parallel). NLopt's BOBYQA needs two dimensions at least: one gain is polished by COBYLA.
void polish(const TuneSpec& spec, TuneEvaluator& eval, TuneResult& r, Recorder& rec, double sigma,
            const std::function<void(const TuneProgress&)>& progress, const std::atomic<bool>* stop) {
  const long budget = static_cast<long>(spec.optimizer.polish_evaluations);
  if (budget <= 0) {
    r.polish_note = "no polish (optimizer.polish_evaluations = 0)";
    return;
  }
  const unsigned n = static_cast<unsigned>(spec.gains.size());
  nlopt::opt opt(n >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_COBYLA, n);
  opt.set_lower_bounds(0.0);
  opt.set_upper_bounds(1.0);
  opt.set_maxeval(static_cast<int>(budget));
  opt.set_xtol_abs(spec.optimizer.polish_xtol);
  opt.set_initial_step(std::clamp(sigma, 10.0 * spec.optimizer.polish_xtol, 0.1));
  struct Ctx {
    const TuneSpec* spec;
    TuneEvaluator* eval;
    TuneResult* r;
    Recorder* rec;
    const std::function<void(const TuneProgress&)>* progress;
    const std::atomic<bool>* stop;
    nlopt::opt* opt;
  } ctx{&spec, &eval, &r, &rec, &progress, stop, &opt};
  opt.set_min_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* data) -> double {
        auto& c = *static_cast<Ctx*>(data);
        const auto gains = gains_at(*c.spec, x);
        const double cost = c.eval->costs({gains}).front();
        c.rec->add("polish", cost, gains);
        ++c.r->polish_evaluations;
        if (*c.progress)
          (*c.progress)(
              {"polish", static_cast<long>(c.r->history.size()) - 1, c.r->best_cost, NAN, &c.r->best_gains});
        if (c.stop != nullptr && c.stop->load()) {
          c.r->cancelled = true;
          c.opt->force_stop();
        }
        return cost;
      },
      &ctx);
  std::vector<double> x = gains_coordinates(spec, r.best_gains);
  double f = 0;
  const double before = r.best_cost;
  try {
    const nlopt::result res = opt.optimize(x, f);
    const char* why = res == nlopt::MAXEVAL_REACHED ? "its evaluation budget"
                      : res == nlopt::XTOL_REACHED  ? "polish_xtol"
                      : res == nlopt::FTOL_REACHED  ? "a flat cost"
                      : res == nlopt::FORCED_STOP   ? "a stop request"
                                                    : "success";
    r.polish_note = std::string(n >= 2 ? "BOBYQA" : "COBYLA") + " stopped on " + why;
  } catch (const std::exception& e) {  // nlopt reports roundoff limits and the like by exceptions
    r.polish_note = std::string(n >= 2 ? "BOBYQA" : "COBYLA") + " ended: " + e.what();
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, " after %ld evaluations; best cost %.6g -> %.6g", r.polish_evaluations,
                before, r.best_cost);
  r.polish_note += buf;
}

}  // namespace

TuneResult run_tuning(const TuneSpec& spec, WorkerPool& pool,
                      const std::function<void(const TuneProgress&)>& progress,
                      const std::atomic<bool>* stop) {
  const auto t0 = Clock::now();
  TuneResult r;
  TuneEvaluator eval(spec, pool);
  Recorder rec{r};
  for (const auto& g : spec.gains) r.start_gains.push_back(g.start);
  r.start_cost = eval.costs({r.start_gains}).front();
  r.best_cost = std::numeric_limits<double>::infinity();
  rec.add("start", r.start_cost, r.start_gains);

  CmaesSettings cs;
  cs.population = static_cast<std::size_t>(spec.optimizer.population);
  cs.sigma0 = spec.optimizer.sigma0;
  cs.max_evaluations = static_cast<long>(spec.optimizer.max_evaluations);
  cs.tol_x = spec.optimizer.tol_x;
  cs.tol_fun = spec.optimizer.tol_fun;
  // IPOP restarts (Auger and Hansen 2005): after a converged run, another from a random point of the
  // box with twice the population, while the budget lasts; the seeds follow from the spec's.
  std::vector<double> x0 = gains_coordinates(spec, r.start_gains);
  std::mt19937_64 restart_rng(spec.seed ^ 0x9E3779B97F4A7C15ull);
  const long budget = static_cast<long>(spec.optimizer.max_evaluations);
  double last_sigma = cs.sigma0;
  for (int run = 0;; ++run) {
    cs.seed = spec.seed + static_cast<std::uint64_t>(run) * 1000003u;
    cs.max_evaluations = budget - r.cma_evaluations;
    Cmaes cma(x0, cs);
    const long before = r.cma_evaluations;
    while (cma.stop() == CmaesStop::none) {
      if (stop != nullptr && stop->load()) {
        r.cancelled = true;
        break;
      }
      const auto& xs = cma.ask();
      std::vector<std::vector<double>> gains;
      for (const auto& x : xs) gains.push_back(gains_at(spec, x));
      const auto costs = eval.costs(gains);
      for (std::size_t k = 0; k < costs.size(); ++k) rec.add("cma-es", costs[k], gains[k]);
      cma.tell(costs);
      r.cma_evaluations = before + cma.evaluations();
      r.generations.push_back({r.cma_evaluations, r.best_cost, cma.sigma()});
      if (progress) progress({"cma-es", r.cma_evaluations, r.best_cost, cma.sigma(), &r.best_gains});
    }
    if (run == 0) {
      r.stop = cma.stop();
      r.evaluations_to_stop = r.cma_evaluations;
    }
    last_sigma = cma.sigma();
    const bool converged = cma.stop() == CmaesStop::tol_x || cma.stop() == CmaesStop::tol_fun;
    const auto next_population = 2 * cma.population();
    if (r.cancelled || !converged || run >= static_cast<int>(spec.optimizer.restarts) ||
        budget - r.cma_evaluations < static_cast<long>(next_population))
      break;
    ++r.restarts;
    cs.population = next_population;
    for (auto& v : x0) v = (static_cast<double>(restart_rng() >> 11) + 0.5) * 0x1.0p-53;
  }
  r.cma_best_cost = r.best_cost;
  if (!r.cancelled) polish(spec, eval, r, rec, last_sigma, progress, stop);

  // The verdict: the base scenario's own gains beside the tuned ones, on the cost and on the nominal plant.
  const auto table = control::controller_gain_table();
  for (const auto& g : spec.gains)
    r.reference.gains.push_back(static_cast<double>(spec.base.gains.*(table[g.row].field)));
  r.tuned.gains = r.best_gains;
  const auto check_costs = eval.costs({r.reference.gains, r.tuned.gains});
  r.reference.cost = check_costs[0];
  r.tuned.cost = check_costs[1];
  TuneCheck* checks[] = {&r.reference, &r.tuned};
  pool.run(2, [&](std::size_t i) {
    checks[i]->nominal = run_scenario(scenario_with_gains(spec, checks[i]->gains));
  });
  for (auto* c : checks) c->held_out = check_held_out(spec, pool, c->gains);
  r.runs = eval.runs() + 2 + 2 * static_cast<long>(r.tuned.held_out.draws);
  r.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

std::string tune_result_json(const TuneSpec& spec, const TuneResult& r, const char* project_version) {
  using nlohmann::json;
  const auto gains_json = [&](const std::vector<double>& g) {
    json o = json::object();
    for (std::size_t i = 0; i < spec.gains.size() && i < g.size(); ++i) o[spec.gains[i].key()] = g[i];
    return o;
  };
  json doc;
  doc["format"] = "smc-workbench-tune-result";
  doc["version"] = 1;
  doc["project_version"] = project_version;
  doc["spec"] = json::parse(spec.document);
  doc["scenario"] = json::parse(scenario_to_json(scenario_with_gains(spec, r.best_gains)));
  doc["start"] = {{"gains", gains_json(r.start_gains)}, {"cost", r.start_cost}};
  doc["best"] = {
      {"gains", gains_json(r.best_gains)}, {"cost", r.best_cost}, {"evaluation", r.best_evaluation}};
  json hist = json::array();
  for (const auto& g : r.generations)
    hist.push_back({{"evaluations", g.evaluations}, {"best_cost", g.best_cost}, {"sigma", g.sigma}});
  doc["cost_history"] = hist;
  doc["counts"] = {{"evaluations", static_cast<long>(r.history.size())},
                   {"cma_evaluations", r.cma_evaluations},
                   {"cma_generations", static_cast<long>(r.generations.size())},
                   {"cma_restarts", r.restarts},
                   {"cma_evaluations_to_first_stop", r.evaluations_to_stop},
                   {"polish_evaluations", r.polish_evaluations},
                   {"runs", r.runs}};
  doc["cma_stop"] = cmaes_stop_name(r.stop);
  doc["converged"] = r.stop == CmaesStop::tol_x || r.stop == CmaesStop::tol_fun;
  doc["cma_best_cost"] = r.cma_best_cost;
  doc["polish"] = r.polish_note;
  doc["cancelled"] = r.cancelled;
  const auto check_json = [&](const TuneCheck& c) {
    json m;
    for (const auto& f : kMetricFields) m[f.key] = c.nominal.metrics.*(f.field);
    json out = {{"gains", gains_json(c.gains)},
                {"cost", c.cost},
                {"nominal_metrics", m},
                {"nominal_verdict", c.nominal.verdict.empty() ? "tracked" : c.nominal.verdict}};
    if (c.held_out.draws > 0) {
      const auto& h = c.held_out;
      json med, worst;
      for (std::size_t i = 0; i < std::size(kMetricFields); ++i) {
        med[kMetricFields[i].key] = h.metric_median[i];
        worst[kMetricFields[i].key] = h.metric_worst[i];
      }
      out["held_out"] = {{"draws", h.draws},           {"cost", h.cost},
                         {"mean_cost", h.mean_cost},   {"worst_cost", h.worst_cost},
                         {"worst_draw", h.worst_draw}, {"tracked_fraction", h.tracked_fraction},
                         {"metrics_median", med},      {"metrics_worst", worst}};
    }
    return out;
  };
  doc["reference"] = check_json(r.reference);
  doc["tuned"] = check_json(r.tuned);
  doc["wall_time_s"] = r.wall_s;
  return doc.dump(2) + "\n";
}

std::string tune_history_csv(const TuneSpec& spec, const TuneResult& r) {
  std::string out;
  io::CsvWriter w(out);
  w.field("evaluation").field("phase").field("cost");
  for (const auto& g : spec.gains) w.field(g.key());
  w.end_row();
  for (const auto& row : r.history) {
    w.integer(static_cast<std::int64_t>(row.evaluation)).field(row.phase).number(row.cost);
    for (double g : row.gains) w.number(g);
    w.end_row();
  }
  return out;
}

}  // namespace smc::model
