#include "identify/identify.h"

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "io/csv.h"
#include "model/inverter.h"
#include "model/param_table.h"

namespace smc::identify {

namespace {

using Row = control::FieldSpec<model::PlantParams>;

// One fitted parameter: x = value / scale is what the solver moves (order 1).
struct Fit {
  const Row* row;
  double initial, scale, lower, upper;
};

// Keys whose effect needs motion (the speed must leave zero for them to show in a recording).
bool mechanical(std::string_view key) {
  return key == "J_kg_m2" || key.starts_with("F_") || key == "delta_fric_rad_per_s";
}

std::string plant_key(std::string_view k) {
  if (k.starts_with("plant.")) k.remove_prefix(6);
  return std::string(k);
}

std::variant<std::vector<Fit>, std::string> resolve_fits(const std::vector<std::string>& keys,
                                                         const model::PlantParams& start) {
  using Result = std::variant<std::vector<Fit>, std::string>;
  std::vector<Fit> fits;
  for (const auto& given : keys) {
    const std::string key = plant_key(given);
    const Row* row = model::find_param(model::plant_param_table(), key);
    if (!row)
      return Result{"--fit " + given +
                    ": not a plant parameter (the keys of `smc-sim params`, e.g. plant.R_r_Ohm)"};
    const std::string name = std::string("plant.") + row->spec.key;
    if (std::string_view(row->spec.key) == "L_lr_H")
      return Result{
          name +
          ": the split of the leakage between stator and rotor is not identifiable from terminal data; "
          "fit plant.L_ls_H (L_lr_H follows it at the start's ratio Llr/Lls)"};
    if (std::string_view(row->spec.key) == "R_r_ext_Ohm" || std::string_view(row->spec.key) == "turns_ratio")
      return Result{name + ": not separable from the rotor's own resistance; fit plant.R_r_Ohm"};
    if (row->spec.integer) return Result{name + " is a whole number (a count or a switch): it is not fitted"};
    for (const auto& f : fits)
      if (f.row == row) return Result{"--fit names " + name + " twice"};
    const double v = start.*row->field;
    if (!std::isfinite(v)) return Result{name + " = inf at the start: give a finite start value to fit it"};
    Fit f{row, v, v > 0 ? v : 1e-3, 0, 0};
    const bool may_be_zero = mechanical(row->spec.key) && std::string_view(row->spec.key) != "J_kg_m2";
    double lo = may_be_zero ? 0.0 : v / 20.0, hi = v > 0 ? v * 20.0 : row->spec.max_value;
    lo = std::max(lo, row->spec.min_value + (row->spec.min_inclusive ? 0.0 : 1e-12 * f.scale));
    hi = std::min(hi, row->spec.max_value);
    f.lower = lo / f.scale;
    f.upper = hi / f.scale;
    fits.push_back(f);
  }
  return Result{std::move(fits)};
}

// The start plant with the solver's x; L_lr_H follows L_ls_H at the start's ratio.
model::PlantParams apply(const model::PlantParams& start, const std::vector<Fit>& fits, const double* x) {
  model::PlantParams p = start;
  for (std::size_t k = 0; k < fits.size(); ++k) {
    p.*fits[k].row->field = x[k] * fits[k].scale;
    if (std::string_view(fits[k].row->spec.key) == "L_ls_H")
      p.L_lr_H = start.L_lr_H / start.L_ls_H * p.L_ls_H;
  }
  return p;
}

double rms_of(const std::vector<double>& v) {
  double s = 0;
  std::size_t n = 0;
  for (const double x : v)
    if (std::isfinite(x)) {
      s += x * x;
      ++n;
    }
  return n ? std::sqrt(s / static_cast<double>(n)) : 0.0;
}

// RMS of sim - meas per channel over the rows where both are finite.
std::array<double, kFitChannelCount> residual_rms(const RecordedRun& r, const ChannelData& sim) {
  std::array<double, kFitChannelCount> out{};
  for (std::size_t c = 0; c < kFitChannelCount; ++c) {
    if (!r.has[c]) continue;
    std::vector<double> d(r.rows());
    for (std::size_t i = 0; i < r.rows(); ++i) d[i] = sim[c][i] - r.measured[c][i];
    out[c] = rms_of(d);
  }
  return out;
}

// The residuals of one run: (sim - meas) / s_c for each present channel and row (0 where the
// measurement is missing, so the count is fixed).
struct RunCost {
  const RecordedRun* run;
  const std::vector<Fit>* fits;
  const model::PlantParams* start;
  const std::array<double, kFitChannelCount>* inv_scale;

  std::size_t residual_count() const {
    std::size_t channels = 0;
    for (const bool h : run->has) channels += h ? 1 : 0;
    return channels * run->rows();
  }
  bool operator()(double const* const* x, double* residuals) const {
    ChannelData sim;
    std::string why;
    if (!replay_run(*run, apply(*start, *fits, x[0]), sim, why)) return false;
    std::size_t k = 0;
    for (std::size_t c = 0; c < kFitChannelCount; ++c) {
      if (!run->has[c]) continue;
      for (std::size_t i = 0; i < run->rows(); ++i) {
        const double m = run->measured[c][i];
        const double r = std::isfinite(m) ? (sim[c][i] - m) * (*inv_scale)[c] : 0.0;
        if (!std::isfinite(r)) return false;
        residuals[k++] = r;
      }
    }
    return true;
  }
};

// One residual block per run `use` accepts (RunCost: forward differences, Huber loss at 3 sigma)
// over the parameter block x, bounded by the fits' ranges. RunCost keeps pointers: runs, fits, start
// and scale must outlive the problem (pass 2 changes scale in place and solves again).
template <class Use>
void add_runs(ceres::Problem& problem, const std::vector<RecordedRun>& runs, const std::vector<Fit>& fits,
              const model::PlantParams& start, const std::vector<std::array<double, kFitChannelCount>>& scale,
              Use use, double* x) {
  ceres::NumericDiffOptions nd;
  nd.relative_step_size = 1e-6;
  for (std::size_t j = 0; j < runs.size(); ++j) {
    if (!use(runs[j])) continue;
    const RunCost rc{&runs[j], &fits, &start, &scale[j]};
    auto* cost = new ceres::DynamicNumericDiffCostFunction<RunCost, ceres::FORWARD>(
        new RunCost(rc), ceres::TAKE_OWNERSHIP, nd);
    cost->AddParameterBlock(static_cast<int>(fits.size()));
    cost->SetNumResiduals(static_cast<int>(rc.residual_count()));
    problem.AddResidualBlock(cost, new ceres::HuberLoss(3.0), x);
  }
  if (problem.NumResidualBlocks() == 0) return;
  for (std::size_t k = 0; k < fits.size(); ++k) {
    problem.SetParameterLowerBound(x, static_cast<int>(k), fits[k].lower);
    problem.SetParameterUpperBound(x, static_cast<int>(k), fits[k].upper);
  }
}

ceres::Problem::Options owning_problem() {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  return po;
}

// The start's refinement: the keys `subset` of `fits` (the others held at x) fitted on the runs
// `use` accepts and the channels `channels` (pass-1 weights), x updated when the solve is usable.
// Returns the iterations taken.
template <class Use>
int fit_subset(const std::vector<RecordedRun>& runs, const std::vector<Fit>& fits,
               const model::PlantParams& start,
               const std::vector<std::array<double, kFitChannelCount>>& inv_scale,
               const std::vector<std::size_t>& subset, Use use, std::array<bool, kFitChannelCount> channels,
               const ceres::Solver::Options& so, std::vector<double>& x) {
  std::vector<Fit> sub;
  std::vector<double> xs;
  for (const std::size_t k : subset) {
    sub.push_back(fits[k]);
    xs.push_back(x[k]);
  }
  const model::PlantParams held = apply(start, fits, x.data());
  std::vector<std::array<double, kFitChannelCount>> scale(runs.size());
  for (std::size_t j = 0; j < runs.size(); ++j)
    for (std::size_t c = 0; c < kFitChannelCount; ++c) scale[j][c] = channels[c] ? inv_scale[j][c] : 0.0;
  ceres::Problem problem(owning_problem());
  add_runs(problem, runs, sub, held, scale, use, xs.data());
  if (problem.NumResidualBlocks() == 0) return 0;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (summary.IsSolutionUsable())
    for (std::size_t k = 0; k < subset.size(); ++k) x[subset[k]] = xs[k];
  return static_cast<int>(summary.iterations.size());
}

// Rs from a dc test (control/ident_sequence.h): the difference of the mean d voltage over the last
// quarter of each level divided by that of the mean d current (a constant drop, e.g. the inverter's
// dead time, cancels; at rest the flux is settled there). 0 when `r` is no dc test or lacks them.
double dc_test_resistance_Ohm(const RecordedRun& r) {
  const auto& id = r.scenario.ident;
  if (control::ident_test(id) != control::IdentTest::dc || !r.has[2] || !r.has[4]) return 0.0;
  const double T_pos = static_cast<double>(r.scenario.drive.position_divider) /
                       static_cast<double>(r.scenario.drive.f_current_Hz);
  const double T = static_cast<double>(id.dc_step_s);
  double v[2] = {0, 0}, i[2] = {0, 0};
  long n[2] = {0, 0};
  for (std::size_t row = 0; row < r.rows(); ++row) {
    const double t = static_cast<double>(r.tick[row]) * T_pos;
    for (int level = 0; level < 2; ++level)
      if (t >= (level + 0.75) * T && t < (level + 1) * T && std::isfinite(r.measured[4][row]) &&
          std::isfinite(r.measured[2][row])) {
        v[level] += r.measured[4][row];
        i[level] += r.measured[2][row];
        ++n[level];
      }
  }
  if (n[0] == 0 || n[1] == 0) return 0.0;
  const double di = i[1] / static_cast<double>(n[1]) - i[0] / static_cast<double>(n[0]);
  const double rs = (v[1] / static_cast<double>(n[1]) - v[0] / static_cast<double>(n[0])) / di;
  return std::abs(di) > 1e-3 && std::isfinite(rs) && rs > 0 ? rs : 0.0;
}

// The caller's progress after each iteration; its false aborts the solve.
struct ProgressCallback : ceres::IterationCallback {
  explicit ProgressCallback(const std::function<bool(const FitProgress&)>& f) : report(f) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (report(FitProgress{pass, s.iteration, s.cost})) return ceres::SOLVER_CONTINUE;
    cancelled = true;
    return ceres::SOLVER_ABORT;
  }
  const std::function<bool(const FitProgress&)>& report;
  int pass = 1;
  bool cancelled = false;
};

}  // namespace

std::optional<std::string> check_fit_keys(const std::vector<std::string>& keys,
                                          const model::PlantParams& start) {
  auto resolved = resolve_fits(keys, start);
  if (auto* e = std::get_if<std::string>(&resolved)) return *e;
  return std::nullopt;
}

std::variant<IdentifyResult, std::string> identify_plant(const std::vector<RecordedRun>& runs,
                                                         const model::PlantParams& given_start,
                                                         const IdentifyOptions& options) {
  using Result = std::variant<IdentifyResult, std::string>;
  const auto t0 = std::chrono::steady_clock::now();
  if (runs.empty()) return Result{"no recording to fit"};
  IdentifyResult out;
  // The start: the given plant, with Rs from a dc test's two levels when there is one.
  model::PlantParams start = given_start;
  for (const auto& r : runs)
    if (const double rs = dc_test_resistance_Ohm(r); rs > 0) {
      start.R_s_Ohm = rs;
      out.notes.push_back("plant.R_s_Ohm starts at " + io::format_number(rs) +
                          " Ohm, dv/di of the dc test's levels (" + r.name + ")");
      break;
    }
  std::vector<std::string> keys = options.fit;
  if (keys.empty())
    for (const char* k : kDefaultFit) keys.emplace_back(k);
  auto resolved = resolve_fits(keys, start);
  if (auto* e = std::get_if<std::string>(&resolved)) return Result{*e};
  const std::vector<Fit> fits = std::get<std::vector<Fit>>(std::move(resolved));
  const std::size_t n = fits.size();

  std::size_t rows = 0;
  double max_omega = 0.0;
  for (const auto& r : runs) {
    rows += r.rows();
    max_omega = std::max(max_omega, r.max_abs_omega());
  }
  if (rows < std::max<std::size_t>(100, 20 * n))
    return Result{"too few samples: " + std::to_string(rows) + " in all, a fit of " + std::to_string(n) +
                  " parameters needs at least " + std::to_string(std::max<std::size_t>(100, 20 * n))};
  for (const auto& f : fits)
    if (mechanical(f.row->spec.key) && max_omega < 0.05)
      return Result{"speed never left zero (max |omega| = " + io::format_number(max_omega, 3) +
                    " rad/s): plant." + f.row->spec.key + " is not identifiable from " +
                    (runs.size() == 1 ? "this recording" : "these recordings")};

  // Pass-1 scales: each channel's RMS (a relative output error); the start plant's residuals.
  std::vector<std::array<double, kFitChannelCount>> inv_scale(runs.size());
  std::vector<std::array<double, kFitChannelCount>> initial_rms(runs.size());
  for (std::size_t j = 0; j < runs.size(); ++j) {
    const auto& r = runs[j];
    ChannelData sim;
    std::string why;
    if (!replay_run(r, start, sim, why))
      return Result{r.name + ": the replay with the start plant failed: " + why};
    initial_rms[j] = residual_rms(r, sim);
    for (std::size_t c = 0; c < kFitChannelCount; ++c)
      inv_scale[j][c] = r.has[c] ? 1.0 / std::max(rms_of(r.measured[c]), 1e-3) : 0.0;
  }

  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) x[k] = fits[k].initial / fits[k].scale;
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-10;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = 1;
  ProgressCallback progress(options.progress);
  if (options.progress) so.callbacks.push_back(&progress);
  ceres::Solver::Summary summary;
  // Pass 0, staged starts: the keys that runs of one kind determine, fitted on those runs alone
  // with the other keys held, before the full fit (see fit_subset()).
  std::vector<std::size_t> mech, elec;
  for (std::size_t k = 0; k < n; ++k) (mechanical(fits[k].row->spec.key) ? mech : elec).push_back(k);
  // At rest: a standstill test (whose shaft a noisy current sensor may still jog by a count, so
  // that the encoder's speed reads steps), or a run whose speed never left zero.
  const auto at_rest = [](const RecordedRun& r) {
    const auto t = control::ident_test(r.scenario.ident);
    return t == control::IdentTest::dc || t == control::IdentTest::ac || r.max_abs_omega() < 0.05;
  };
  const bool some_turn = std::any_of(runs.begin(), runs.end(), [&](const auto& r) { return !at_rest(r); });
  const bool some_rest = std::any_of(runs.begin(), runs.end(), at_rest);
  progress.pass = 0;
  // 0a: with tests at rest (dc, ac) among rotating ones, the electrical keys from those first: at
  // rest they see no mechanics, and the rotating tests' torque (so J) needs them right.
  if (!elec.empty() && some_rest && some_turn) {
    out.iterations +=
        fit_subset(runs, fits, start, inv_scale, elec, at_rest, {true, true, true, true, true, true}, so, x);
    if (progress.cancelled) return Result{kFitCancelled};
  }
  // 0b: the mechanical keys alone, on the angle and speed of the runs that turn. The replay
  // integrates the recorded torque command open loop, so a wrong J or friction makes its angle
  // drift (18 rad after 1 s from half the inertia); behind a dead-time inverter the currents and
  // voltages then carry the drop's sixth-harmonic pattern locked to the wrong angle: residuals whose
  // derivative is large but uncorrelated with them, which swamp the normal equations and stall the
  // fit (J 0.055 for 0.12). Angle and speed depend smoothly on J and friction; once they agree, the
  // full fit starts within the electrical channels' basin.
  if (!mech.empty()) {
    out.iterations += fit_subset(
        runs, fits, start, inv_scale, mech, [&](const auto& r) { return !at_rest(r); },
        {true, true, false, false, false, false}, so, x);
    if (progress.cancelled) return Result{kFitCancelled};
  }
  ceres::Problem problem(owning_problem());
  add_runs(
      problem, runs, fits, start, inv_scale, [](const RecordedRun&) { return true; }, x.data());
  progress.pass = 1;
  ceres::Solve(so, &problem, &summary);
  if (progress.cancelled) return Result{kFitCancelled};
  out.iterations += static_cast<int>(summary.iterations.size());
  if (options.reweight) {
    // Pass 2: each channel weighted by its own residual at pass 1's solution.
    for (std::size_t j = 0; j < runs.size(); ++j) {
      ChannelData sim;
      std::string why;
      if (!replay_run(runs[j], apply(start, fits, x.data()), sim, why))
        return Result{runs[j].name + ": the replay diverged at the fit's solution: " + why};
      const auto rms = residual_rms(runs[j], sim);
      for (std::size_t c = 0; c < kFitChannelCount; ++c)
        if (runs[j].has[c])
          inv_scale[j][c] = 1.0 / std::max(rms[c], 1e-9 * std::max(rms_of(runs[j].measured[c]), 1.0));
    }
    progress.pass = 2;
    ceres::Solve(so, &problem, &summary);
    if (progress.cancelled) return Result{kFitCancelled};
    out.iterations += static_cast<int>(summary.iterations.size());
  }
  out.termination = summary.BriefReport();
  if (!summary.IsSolutionUsable()) return Result{"the fit failed: " + summary.message};

  // Uncertainty from the Jacobian at the solution, without the robust loss.
  ceres::Problem::EvaluateOptions eo;
  eo.apply_loss_function = false;
  double cost = 0;
  std::vector<double> res;
  ceres::CRSMatrix jac;
  if (!problem.Evaluate(eo, &cost, &res, nullptr, &jac))
    return Result{"the fit's Jacobian could not be evaluated"};
  const std::size_t m = res.size();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(n));
  for (int i = 0; i < jac.num_rows; ++i)
    for (int p = jac.rows[static_cast<std::size_t>(i)]; p < jac.rows[static_cast<std::size_t>(i) + 1]; ++p)
      J(i, jac.cols[static_cast<std::size_t>(p)]) = jac.values[static_cast<std::size_t>(p)];
  Eigen::VectorXd norms = J.colwise().norm();
  const double max_norm = norms.maxCoeff();
  for (std::size_t k = 0; k < n; ++k)
    if (!(norms(static_cast<Eigen::Index>(k)) > 1e-9 * max_norm))
      return Result{std::string("plant.") + fits[k].row->spec.key +
                    " is not identifiable from these recordings: they do not depend on it"};
  const Eigen::MatrixXd Jn = J * norms.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd A = Jn.transpose() * Jn;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A);
  if (eig.eigenvalues()(0) < 1e-12 * eig.eigenvalues()(static_cast<Eigen::Index>(n) - 1)) {
    // The direction without information: name the parameters that make it up.
    const Eigen::VectorXd v = eig.eigenvectors().col(0);
    std::string which;
    for (std::size_t k = 0; k < n; ++k)
      if (std::abs(v(static_cast<Eigen::Index>(k))) > 0.3)
        which += (which.empty() ? "plant." : " and plant.") + std::string(fits[k].row->spec.key);
    return Result{which +
                  " are not separately identifiable from these recordings (their effects on the outputs "
                  "are proportional): fix one of them"};
  }
  const double sigma2 = m > n ? 2.0 * cost / static_cast<double>(m - n) : 0.0;  // cost = |r|^2 / 2
  const Eigen::MatrixXd Ainv = A.inverse();
  const Eigen::MatrixXd cov =
      sigma2 * (norms.cwiseInverse().asDiagonal() * Ainv * norms.cwiseInverse().asDiagonal());
  out.sigma = std::sqrt(sigma2);
  out.plant = apply(start, fits, x.data());
  out.correlation.assign(n, std::vector<double>(n, 0.0));
  for (std::size_t k = 0; k < n; ++k) {
    FittedParam fp;
    fp.key = std::string("plant.") + fits[k].row->spec.key;
    fp.unit = fits[k].row->spec.unit;
    fp.initial = fits[k].initial;
    fp.value = x[k] * fits[k].scale;
    fp.standard_error =
        std::sqrt(std::max(0.0, cov(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k)))) *
        fits[k].scale;
    fp.lower = fits[k].lower * fits[k].scale;
    fp.upper = fits[k].upper * fits[k].scale;
    fp.at_bound = x[k] <= fits[k].lower * (1 + 1e-9) || x[k] >= fits[k].upper * (1 - 1e-9);
    if (fp.at_bound)
      out.notes.push_back(fp.key + " ended on a bound of its search range [" + io::format_number(fp.lower) +
                          ", " + io::format_number(fp.upper) + "] " + fp.unit + ": the data push it beyond");
    out.params.push_back(fp);
    for (std::size_t l = 0; l < n; ++l) {
      const auto K = static_cast<Eigen::Index>(k), L = static_cast<Eigen::Index>(l);
      // From (J^T J)^-1 itself: the same as from Cov, and defined also when the residual is zero.
      out.correlation[k][l] = Ainv(K, L) / std::sqrt(Ainv(K, K) * Ainv(L, L));
    }
  }
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t l = k + 1; l < n; ++l)
      if (std::abs(out.correlation[k][l]) > 0.99)
        out.notes.push_back(out.params[k].key + " and " + out.params[l].key + " are strongly correlated (" +
                            io::format_number(out.correlation[k][l], 4) +
                            "): these recordings hardly tell them apart");

  // The information bound: the Jacobian's rows back in the channels' units, weighted by the sensors'
  // noise (information_bound.h) instead of the fit's weights.
  std::vector<NoiseModel> noise(runs.size());
  std::vector<std::array<double, kFitChannelCount>> tau(runs.size());
  {
    Eigen::MatrixXd F = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    Eigen::MatrixXd Fc = F;
    std::size_t row = 0;
    bool any = false;
    for (std::size_t j = 0; j < runs.size(); ++j) {
      noise[j] = sensor_noise(runs[j].scenario, options.configured_noise_sd);
      for (std::size_t c = 0; c < kFitChannelCount; ++c) {
        tau[j][c] = 1.0;
        if (!runs[j].has[c]) continue;
        const auto rows_c = static_cast<Eigen::Index>(runs[j].rows());
        const auto first = static_cast<Eigen::Index>(row);
        row += runs[j].rows();
        if (!noise[j][c].counted) continue;
        // The residuals are (sim - meas) / s_c: s_c times them is the channel's own error.
        const double s_c = 1.0 / inv_scale[j][c];
        std::vector<double> e(runs[j].rows());
        for (std::size_t i = 0; i < e.size(); ++i) e[i] = res[static_cast<std::size_t>(first) + i] * s_c;
        tau[j][c] = integrated_autocorrelation(e);
        const Eigen::MatrixXd Jc = J.middleRows(first, rows_c) * (s_c / noise[j][c].sd);
        const Eigen::MatrixXd info = Jc.transpose() * Jc;
        F += info;
        Fc += info / tau[j][c];
        any = true;
      }
    }
    const auto bound = [&](const Eigen::MatrixXd& info, auto&& set) {
      Eigen::LDLT<Eigen::MatrixXd> ldlt(info);
      if (ldlt.info() != Eigen::Success || !ldlt.isPositive() ||
          ldlt.vectorD().minCoeff() <= 1e-14 * ldlt.vectorD().maxCoeff())
        return false;
      const Eigen::MatrixXd inv =
          ldlt.solve(Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n)));
      for (std::size_t k = 0; k < n; ++k) {
        const auto K = static_cast<Eigen::Index>(k);
        set(out.params[k],
            std::sqrt(std::max(0.0, inv(K, K))) * fits[k].scale / std::abs(out.params[k].value));
      }
      return true;
    };
    if (!any)
      out.crlb_note =
          "no information bound: every channel is ideal (no quantisation, no configured noise) or derived";
    else if (!bound(F, [](FittedParam& p, double v) { p.crlb_relative = v; }) ||
             !bound(Fc, [](FittedParam& p, double v) { p.crlb_correlated_relative = v; }))
      out.crlb_note = "no information bound: the measured channels do not determine every parameter";
  }

  // Recordings whose drive sat at its voltage limit: the current loops' conditional anti-windup
  // switches there, so the replay jumps for any change of a parameter and the fit has no derivative
  // (e.g. a no_load test whose speed loop acts on an unfiltered, quantised speed).
  for (const auto& r : runs) {
    if (!r.has[4] || !r.has[5]) continue;
    const double limit = model::linear_limit_V(model::Modulation::space_vector, r.scenario.inverter.V_dc_V);
    std::size_t at = 0;
    for (std::size_t i = 0; i < r.rows(); ++i)
      if (std::hypot(r.measured[4][i], r.measured[5][i]) >= 0.995 * limit) ++at;
    if (r.rows() > 0 && at * 50 > r.rows())
      out.notes.push_back(
          r.name + ": the drive's voltage is at its limit on " +
          io::format_number(100.0 * static_cast<double>(at) / static_cast<double>(r.rows()), 2) +
          " % of the rows, where the current loops' anti-windup switches and the replay has no "
          "derivative: the fit may be off (filter the measured speed, sensors.speed_filter_Hz, or "
          "lower the speed loop's gains)");
  }

  // What was tied or held.
  const auto fitted = [&](std::string_view key) {
    return std::any_of(fits.begin(), fits.end(), [&](const Fit& f) { return key == f.row->spec.key; });
  };
  if (fitted("L_ls_H"))
    out.notes.push_back("plant.L_lr_H follows plant.L_ls_H at the start's ratio Llr/Lls = " +
                        io::format_number(start.L_lr_H / start.L_ls_H) +
                        " (the leakage split is not identifiable from terminal data)");
  if (fitted("R_r_Ohm") && start.r_ext_connected != 0.0)
    out.notes.push_back("plant.R_r_Ohm is the rotor's own resistance; the referred RrEXT N^2*RrEXT = " +
                        io::format_number(start.turns_ratio * start.turns_ratio * start.R_r_ext_Ohm) +
                        " Ohm is held");
  if (!fitted("R_c_Ohm"))
    out.notes.push_back("plant.R_c_Ohm (core loss) is held at " + io::format_number(start.R_c_Ohm) +
                        " Ohm (it needs a no-load run at speed)");

  for (std::size_t j = 0; j < runs.size(); ++j) {
    ChannelData sim;
    std::string why;
    replay_run(runs[j], out.plant, sim, why);
    const auto rms = residual_rms(runs[j], sim);
    RunResidual rr{runs[j].name, runs[j].rows(), {}};
    for (std::size_t c = 0; c < kFitChannelCount; ++c)
      if (runs[j].has[c])
        rr.channels.push_back({kFitChannels[c], rms[c], initial_rms[j][c], rms_of(runs[j].measured[c]),
                               noise[j][c], tau[j][c]});
    out.runs.push_back(std::move(rr));
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return Result{std::move(out)};
}

}  // namespace smc::identify
