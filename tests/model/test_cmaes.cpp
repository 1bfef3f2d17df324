// CMA-ES (model/cmaes.h) on analytic functions in the unit box, and the worker pool that evaluates its
// candidates (model/worker_pool.h): convergence on the sphere and on Rosenbrock, an optimum on the
// box's edge, the same seed giving the same run, the result independent of the number of jobs.
#include <QTest>
#include <atomic>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <vector>

#include "model/cmaes.h"
#include "model/worker_pool.h"

using namespace smc::model;

namespace {

using Fn = std::function<double(const std::vector<double>&)>;

struct Run {
  std::vector<double> costs;  // every evaluation, in order
  std::vector<double> best_x;
  double best = 0;
  CmaesStop stop = CmaesStop::none;
  long evaluations = 0;
};

// The tuner's loop: each generation evaluated on the pool, each cost into its slot.
Run minimise(const Fn& f, const std::vector<double>& x0, const CmaesSettings& s, WorkerPool& pool) {
  Cmaes cma(x0, s);
  Run r;
  while (cma.stop() == CmaesStop::none) {
    const auto& xs = cma.ask();
    std::vector<double> c(xs.size());
    pool.run(xs.size(), [&](std::size_t k) { c[k] = f(xs[k]); });
    r.costs.insert(r.costs.end(), c.begin(), c.end());
    cma.tell(c);
  }
  r.best_x = cma.best_x();
  r.best = cma.best_cost();
  r.stop = cma.stop();
  r.evaluations = cma.evaluations();
  return r;
}

double sphere(const std::vector<double>& x, double centre) {
  double s = 0;
  for (double v : x) s += (v - centre) * (v - centre);
  return s;
}

// Rosenbrock on [-2, 2]^n mapped onto the box: its minimum (1, ..., 1) lies at u = 0.75.
double rosenbrock(const std::vector<double>& u) {
  double s = 0;
  for (std::size_t i = 0; i + 1 < u.size(); ++i) {
    const double a = 4 * u[i] - 2, b = 4 * u[i + 1] - 2;
    s += 100 * (b - a * a) * (b - a * a) + (1 - a) * (1 - a);
  }
  return s;
}

}  // namespace

class TestCmaes : public QObject {
  Q_OBJECT
 private slots:
  void sphere_converges() {
    WorkerPool pool(1);
    CmaesSettings s;
    s.tol_x = 1e-6;
    s.tol_fun = 1e-14;
    const auto r = minimise([](const auto& x) { return sphere(x, 0.3); }, {0.9, 0.9, 0.1, 0.6}, s, pool);
    QVERIFY2(r.stop == CmaesStop::tol_x || r.stop == CmaesStop::tol_fun, cmaes_stop_name(r.stop));
    QVERIFY(r.evaluations < 3000);
    for (double v : r.best_x) QVERIFY2(std::abs(v - 0.3) < 1e-4, qPrintable(QString::number(v)));
    QVERIFY(r.best < 1e-8);
  }

  void rosenbrock_in_a_box_converges() {
    WorkerPool pool(1);
    CmaesSettings s;
    s.tol_x = 1e-7;
    s.tol_fun = 1e-15;
    s.max_evaluations = 10000;
    const auto r = minimise(rosenbrock, {0.1, 0.2, 0.3}, s, pool);
    QVERIFY2(r.stop != CmaesStop::budget, cmaes_stop_name(r.stop));
    for (double v : r.best_x) QVERIFY2(std::abs(v - 0.75) < 1e-3, qPrintable(QString::number(v)));
    QVERIFY2(r.best < 1e-6, qPrintable(QString::number(r.best)));
  }

  void optimum_on_the_bound_is_found() {
    // The sphere's centre lies outside the box: the optimum is the corner (1, 1) (clipped candidates).
    WorkerPool pool(1);
    CmaesSettings s;
    s.tol_x = 1e-6;
    const auto r = minimise([](const auto& x) { return sphere(x, 1.5); }, {0.2, 0.5}, s, pool);
    for (double v : r.best_x) QVERIFY(v > 1.0 - 1e-4 && v <= 1.0);
  }

  void every_candidate_lies_in_the_box() {
    CmaesSettings s;
    s.sigma0 = 1.0;  // most samples fall outside before clipping
    Cmaes cma({0.0, 1.0, 0.5}, s);
    for (int g = 0; g < 20; ++g) {
      const auto& xs = cma.ask();
      std::vector<double> c;
      for (const auto& x : xs) {
        for (double v : x) QVERIFY(v >= 0.0 && v <= 1.0);
        c.push_back(sphere(x, 0.7));
      }
      cma.tell(c);
    }
  }

  void budget_is_not_exceeded() {
    WorkerPool pool(1);
    CmaesSettings s;
    s.max_evaluations = 50;
    s.tol_x = 1e-30;
    s.tol_fun = 0;
    const auto r = minimise(rosenbrock, {0.1, 0.1, 0.1, 0.1}, s, pool);
    QCOMPARE(r.stop, CmaesStop::budget);
    QVERIFY(r.evaluations <= 50);
    QVERIFY(r.evaluations > 50 - 8);  // lambda = 8 for n = 4: the last generation that fits ran
  }

  void same_seed_same_run_other_seed_other_run() {
    WorkerPool pool(1);
    CmaesSettings s;
    s.max_evaluations = 400;
    const auto a = minimise(rosenbrock, {0.1, 0.2}, s, pool);
    const auto b = minimise(rosenbrock, {0.1, 0.2}, s, pool);
    QCOMPARE(a.costs, b.costs);  // bit for bit
    s.seed = 2;
    const auto c = minimise(rosenbrock, {0.1, 0.2}, s, pool);
    QVERIFY(a.costs != c.costs);
  }

  void one_or_two_jobs_give_the_same_run() {
    WorkerPool one(1), two(2);
    CmaesSettings s;
    s.max_evaluations = 600;
    s.population = 12;
    const auto a = minimise(rosenbrock, {0.1, 0.2, 0.9}, s, one);
    const auto b = minimise(rosenbrock, {0.1, 0.2, 0.9}, s, two);
    QCOMPARE(a.costs, b.costs);
    QCOMPARE(a.best_x, b.best_x);
  }

  void nan_costs_rank_last() {
    // A cost that is NaN on half the box must not attract the search.
    WorkerPool pool(1);
    CmaesSettings s;
    s.tol_x = 1e-5;
    const auto r = minimise([](const auto& x) { return x[0] > 0.5 ? std::nan("") : sphere(x, 0.25); },
                            {0.4, 0.4}, s, pool);
    QVERIFY(std::abs(r.best_x[0] - 0.25) < 1e-3 && std::abs(r.best_x[1] - 0.25) < 1e-3);
  }

  void pool_runs_each_task_once_and_passes_exceptions() {
    WorkerPool pool(2);
    QCOMPARE(pool.jobs(), 2u);
    for (int batch = 0; batch < 50; ++batch) {
      std::vector<std::atomic<int>> hits(97);
      pool.run(hits.size(), [&](std::size_t i) { hits[i].fetch_add(1); });
      for (const auto& h : hits) QCOMPARE(h.load(), 1);
    }
    bool thrown = false;
    try {
      pool.run(10, [](std::size_t i) {
        if (i == 7) throw std::runtime_error("task 7");
      });
    } catch (const std::runtime_error& e) {
      thrown = std::string(e.what()) == "task 7";
    }
    QVERIFY(thrown);
    std::atomic<int> after{0};
    pool.run(5, [&](std::size_t) { after.fetch_add(1); });  // usable after an exception
    QCOMPARE(after.load(), 5);
  }
};

QTEST_GUILESS_MAIN(TestCmaes)
#include "test_cmaes.moc"
