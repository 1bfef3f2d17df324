#pragma once
// CMA-ES, the (mu/mu_w, lambda) covariance matrix adaptation evolution strategy with cumulative
// step-size adaptation (Hansen, "The CMA Evolution Strategy: A Tutorial", 2016, with its default
// parameters), minimising a cost over the unit box [0, 1]^n (callers map their bounds onto it).
//
// Each generation samples lambda candidates x_k = m + sigma * B D z_k, z_k ~ N(0, I), from a seeded
// generator (the same seed gives the same candidates); the caller evaluates them (in parallel: the
// results go by index) and tells the costs. Boundary handling: a candidate is projected onto the box
// (each coordinate clipped) and the projected point is both evaluated and used in the updates, so the
// mean stays inside the box and the distribution shrinks along a bound the optimum lies on.
// A NaN cost ranks last; ties rank by candidate index.
//
// Stops (stop()): the evaluation budget (a generation that would exceed it is not started); tol_x:
// sigma * sqrt(max C_ii) and sigma * max |p_c| below tol_x; tol_fun: the best costs of the last
// 10 + ceil(30 n / lambda) generations and all costs of the current one within tol_fun * (1 + |best|);
// an ill-conditioned C (condition number > 1e14). Eigen is used inside, not in this interface.
#include <cstdint>
#include <memory>
#include <vector>

namespace smc::model {

struct CmaesSettings {
  std::size_t population = 0;  ///< lambda; 0: 4 + floor(3 ln n)
  double sigma0 = 0.3;         ///< initial step size, in box units
  long max_evaluations = 3000;
  double tol_x = 1e-3;    ///< in box units
  double tol_fun = 1e-6;  ///< relative to 1 + |best cost|
  std::uint64_t seed = 1;
};

enum class CmaesStop { none, budget, tol_x, tol_fun, condition };
/// "evaluation budget", "tol_x", ...
const char* cmaes_stop_name(CmaesStop s);

class Cmaes {
 public:
  /// x0: the start mean, in [0, 1]^n (clipped onto it), n >= 1.
  Cmaes(const std::vector<double>& x0, const CmaesSettings& settings);
  ~Cmaes();
  Cmaes(const Cmaes&) = delete;
  Cmaes& operator=(const Cmaes&) = delete;

  std::size_t dimension() const;
  std::size_t population() const;

  /// The next generation's lambda candidates, each in [0, 1]^n.
  const std::vector<std::vector<double>>& ask();
  /// Their costs, in the order ask() gave them; updates the distribution and the stop state.
  void tell(const std::vector<double>& costs);

  CmaesStop stop() const;
  long evaluations() const;
  long generations() const;
  double sigma() const;
  const std::vector<double>& mean() const;
  /// The best candidate told so far and its cost (+inf before the first tell).
  const std::vector<double>& best_x() const;
  double best_cost() const;

 private:
  struct State;
  std::unique_ptr<State> st_;
};

}  // namespace smc::model
