#include "model/cmaes.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>
#include <random>

namespace smc::model {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Standard normal numbers from a 64-bit Mersenne twister by Box-Muller, written out so that a seed
// gives the same sequence with every standard library (std::normal_distribution's is unspecified).
class Normal {
 public:
  explicit Normal(std::uint64_t seed) : rng_(seed) {}
  double operator()() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    const double u1 = uniform_open(), u2 = uniform_open();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * 3.14159265358979323846 * u2;
    spare_ = r * std::sin(a);
    have_spare_ = true;
    return r * std::cos(a);
  }

 private:
  double uniform_open() {  // in (0, 1): 53 random bits, offset by half a step
    return (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
  }
  std::mt19937_64 rng_;
  double spare_ = 0.0;
  bool have_spare_ = false;
};

}  // namespace

const char* cmaes_stop_name(CmaesStop s) {
  switch (s) {
    case CmaesStop::none:
      return "running";
    case CmaesStop::budget:
      return "evaluation budget";
    case CmaesStop::tol_x:
      return "tol_x (step size below tolerance)";
    case CmaesStop::tol_fun:
      return "tol_fun (costs flat within tolerance)";
    case CmaesStop::condition:
      return "covariance ill-conditioned";
  }
  return "?";
}

struct Cmaes::State {
  CmaesSettings set;
  std::size_t n = 0, lambda = 0, mu = 0;
  VectorXd w;  // recombination weights, positive, sum 1
  double mu_eff = 0, cc = 0, cs = 0, c1 = 0, cmu = 0, damps = 0, chi_n = 0;

  VectorXd m, pc, ps, D;  // D: sqrt of C's eigenvalues
  MatrixXd C, B;
  double sigma = 0;
  Normal normal{1};

  std::vector<std::vector<double>> x;  // the candidates of the current generation (projected)
  std::vector<VectorXd> y;             // (x - m) / sigma, for the updates
  bool asked = false;

  long evals = 0, gens = 0;
  std::vector<double> best_x;
  double best_cost = std::numeric_limits<double>::infinity();
  std::deque<double> history;  // best cost per generation, the last hist_len
  std::size_t hist_len = 0;
  CmaesStop stop = CmaesStop::none;
  std::vector<double> mean_out;
};

Cmaes::Cmaes(const std::vector<double>& x0, const CmaesSettings& settings) : st_(std::make_unique<State>()) {
  State& s = *st_;
  s.set = settings;
  s.n = std::max<std::size_t>(1, x0.size());
  const double n = static_cast<double>(s.n);
  s.lambda = settings.population > 0 ? std::max<std::size_t>(2, settings.population)
                                     : 4 + static_cast<std::size_t>(std::floor(3.0 * std::log(n)));
  s.mu = s.lambda / 2;
  s.w.resize(static_cast<Eigen::Index>(s.mu));
  for (std::size_t i = 0; i < s.mu; ++i)
    s.w(static_cast<Eigen::Index>(i)) =
        std::log(static_cast<double>(s.lambda) / 2.0 + 0.5) - std::log(static_cast<double>(i) + 1.0);
  s.w /= s.w.sum();
  s.mu_eff = 1.0 / s.w.squaredNorm();
  const double me = s.mu_eff;
  s.cc = (4.0 + me / n) / (n + 4.0 + 2.0 * me / n);
  s.cs = (me + 2.0) / (n + me + 5.0);
  s.c1 = 2.0 / ((n + 1.3) * (n + 1.3) + me);
  s.cmu = std::min(1.0 - s.c1, 2.0 * (me - 2.0 + 1.0 / me) / ((n + 2.0) * (n + 2.0) + me));
  s.damps = 1.0 + 2.0 * std::max(0.0, std::sqrt((me - 1.0) / (n + 1.0)) - 1.0) + s.cs;
  s.chi_n = std::sqrt(n) * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));

  s.m = VectorXd::Constant(static_cast<Eigen::Index>(s.n), 0.5);
  for (std::size_t i = 0; i < x0.size(); ++i)
    s.m(static_cast<Eigen::Index>(i)) = std::isfinite(x0[i]) ? std::clamp(x0[i], 0.0, 1.0) : 0.5;
  s.pc = VectorXd::Zero(s.m.size());
  s.ps = VectorXd::Zero(s.m.size());
  s.C = MatrixXd::Identity(s.m.size(), s.m.size());
  s.B = s.C;
  s.D = VectorXd::Ones(s.m.size());
  s.sigma = settings.sigma0 > 0 ? settings.sigma0 : 0.3;
  s.normal = Normal(settings.seed);
  s.hist_len = 10 + static_cast<std::size_t>(std::ceil(30.0 * n / static_cast<double>(s.lambda)));
  s.best_x.assign(s.n, 0.5);
  for (std::size_t i = 0; i < s.n; ++i) s.best_x[i] = s.m(static_cast<Eigen::Index>(i));
  if (settings.max_evaluations < static_cast<long>(s.lambda)) s.stop = CmaesStop::budget;
}

Cmaes::~Cmaes() = default;

std::size_t Cmaes::dimension() const {
  return st_->n;
}
std::size_t Cmaes::population() const {
  return st_->lambda;
}

const std::vector<std::vector<double>>& Cmaes::ask() {
  State& s = *st_;
  const auto n = static_cast<Eigen::Index>(s.n);
  s.x.assign(s.lambda, std::vector<double>(s.n));
  s.y.assign(s.lambda, VectorXd(n));
  VectorXd z(n);
  for (std::size_t k = 0; k < s.lambda; ++k) {
    for (Eigen::Index i = 0; i < n; ++i) z(i) = s.normal();
    const VectorXd xk = s.m + s.sigma * (s.B * s.D.cwiseProduct(z));
    for (Eigen::Index i = 0; i < n; ++i) {
      const double clipped = std::clamp(xk(i), 0.0, 1.0);
      s.x[k][static_cast<std::size_t>(i)] = clipped;
      s.y[k](i) = (clipped - s.m(i)) / s.sigma;
    }
  }
  s.asked = true;
  return s.x;
}

void Cmaes::tell(const std::vector<double>& costs) {
  State& s = *st_;
  if (!s.asked || costs.size() != s.lambda) return;
  s.asked = false;
  const auto n = static_cast<Eigen::Index>(s.n);
  // Rank: NaN last, ties by index (a stable sort on a total order).
  std::vector<std::size_t> order(s.lambda);
  std::iota(order.begin(), order.end(), std::size_t{0});
  const auto key = [&](std::size_t k) {
    return std::isnan(costs[k]) ? std::numeric_limits<double>::infinity() : costs[k];
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  s.evals += static_cast<long>(s.lambda);
  ++s.gens;
  const double gen_best = key(order.front());
  if (gen_best < s.best_cost) {
    s.best_cost = gen_best;
    s.best_x = s.x[order.front()];
  }

  // Mean: the weighted recombination of the mu best (projected) steps.
  VectorXd y_w = VectorXd::Zero(n);
  for (std::size_t i = 0; i < s.mu; ++i) y_w += s.w(static_cast<Eigen::Index>(i)) * s.y[order[i]];
  s.m += s.sigma * y_w;
  for (Eigen::Index i = 0; i < n; ++i) s.m(i) = std::clamp(s.m(i), 0.0, 1.0);  // rounding only

  // Evolution paths; C^(-1/2) = B D^-1 B^T.
  const VectorXd c_inv_sqrt_y = s.B * (s.B.transpose() * y_w).cwiseQuotient(s.D);
  s.ps = (1.0 - s.cs) * s.ps + std::sqrt(s.cs * (2.0 - s.cs) * s.mu_eff) * c_inv_sqrt_y;
  const double ps_norm = s.ps.norm();
  const double decay = 1.0 - std::pow(1.0 - s.cs, 2.0 * static_cast<double>(s.gens));
  const bool hsig =
      ps_norm / std::sqrt(std::max(decay, 1e-300)) < (1.4 + 2.0 / (static_cast<double>(s.n) + 1.0)) * s.chi_n;
  s.pc = (1.0 - s.cc) * s.pc + (hsig ? std::sqrt(s.cc * (2.0 - s.cc) * s.mu_eff) : 0.0) * y_w;

  // Covariance: rank-one (the path) plus rank-mu (the selected steps).
  MatrixXd rank_mu = MatrixXd::Zero(n, n);
  for (std::size_t i = 0; i < s.mu; ++i) {
    const VectorXd& yi = s.y[order[i]];
    rank_mu.noalias() += s.w(static_cast<Eigen::Index>(i)) * yi * yi.transpose();
  }
  const double old_weight = 1.0 - s.c1 - s.cmu + (hsig ? 0.0 : s.c1 * s.cc * (2.0 - s.cc));
  s.C = old_weight * s.C + s.c1 * s.pc * s.pc.transpose() + s.cmu * rank_mu;
  s.C = 0.5 * (s.C + s.C.transpose());

  // Step size; capped at a few box widths, where every candidate would be clipped anyway.
  s.sigma *= std::exp((s.cs / s.damps) * (ps_norm / s.chi_n - 1.0));
  s.sigma = std::min(s.sigma, 4.0);

  Eigen::SelfAdjointEigenSolver<MatrixXd> eig(s.C);
  s.B = eig.eigenvectors();
  const VectorXd ev = eig.eigenvalues().cwiseMax(1e-300);
  s.D = ev.cwiseSqrt();

  // Stop criteria.
  std::vector<double> sorted;
  for (std::size_t k : order) sorted.push_back(key(k));
  s.history.push_back(gen_best);
  if (s.history.size() > s.hist_len) s.history.pop_front();
  const double tol_f = s.set.tol_fun * (1.0 + std::abs(s.best_cost));
  const auto [hmin, hmax] = std::minmax_element(s.history.begin(), s.history.end());
  const bool flat =
      s.history.size() >= s.hist_len && *hmax - *hmin <= tol_f && sorted.back() - sorted.front() <= tol_f;
  const double sd_max = s.sigma * std::sqrt(s.C.diagonal().maxCoeff());
  const bool small = sd_max < s.set.tol_x && s.sigma * s.pc.cwiseAbs().maxCoeff() < s.set.tol_x;
  if (small) {
    s.stop = CmaesStop::tol_x;
  } else if (flat) {
    s.stop = CmaesStop::tol_fun;
  } else if (ev.maxCoeff() > 1e14 * ev.minCoeff()) {
    s.stop = CmaesStop::condition;
  } else if (s.evals + static_cast<long>(s.lambda) > s.set.max_evaluations) {
    s.stop = CmaesStop::budget;
  }
}

CmaesStop Cmaes::stop() const {
  return st_->stop;
}
long Cmaes::evaluations() const {
  return st_->evals;
}
long Cmaes::generations() const {
  return st_->gens;
}
double Cmaes::sigma() const {
  return st_->sigma;
}
const std::vector<double>& Cmaes::mean() const {
  st_->mean_out.assign(st_->m.data(), st_->m.data() + st_->m.size());
  return st_->mean_out;
}
const std::vector<double>& Cmaes::best_x() const {
  return st_->best_x;
}
double Cmaes::best_cost() const {
  return st_->best_cost;
}

}  // namespace smc::model
