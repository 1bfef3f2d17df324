#pragma once
// PlantSimulator: advances the plant (plant.h) in double precision over an interval with the inputs
// held, in fixed sub-steps of at most max_step_s, and stops with a SimFault - the time, the variable
// and its value - as soon as a state is non-finite or beyond physical bounds. It never returns NaN.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "model/integrator.h"
#include "model/plant.h"

namespace smc::model {

struct SimFault {
  double t_s = 0.0;
  std::string variable;  ///< e.g. "i_dm_A"
  double value = 0.0;
  std::string message;  ///< complete sentence for the user
};

struct IntegratorSettings {
  Method method = Method::rk4;
  double max_step_s = 10e-6;  ///< default half the RK4 limit of the paper machine (~21 us)
};

/// |lambda| of the stiffest electrical mode, from the circuit: with core loss, the current through
/// Rc closes through Lm and the parallel leakages, lambda ~ -Rc (1/Lm + 1/Lls + 1/Llr); without it,
/// the stator transient ~ -(Rs/(sigma Ls) + Rr/(sigma Lr)).
double stiff_mode_magnitude_per_s(const PlantParams& p);

/// Largest stable explicit step for the method on this machine [s].
double max_stable_step_s(const PlantParams& p, Method m);

/// Bounds beyond which the state is called diverged (well past any physical value of the rig).
inline constexpr double kCurrentBound_A = 1e4;
inline constexpr double kSpeedBound_rad_per_s = 1e4;

/// Fast test of the same bounds (NaN compares false, so it fails the test too).
inline bool plant_state_plausible(const PlantState<double>& x) {
  // Each comparison on its own: a NaN fails it (std::max would skip a NaN after the first value).
  const auto& i = x.i;
  const double B = kCurrentBound_A;
  return std::abs(i.i_ds_A) <= B && std::abs(i.i_qs_A) <= B && std::abs(i.i_dr_A) <= B &&
         std::abs(i.i_qr_A) <= B && std::abs(i.i_dm_A) <= B && std::abs(i.i_qm_A) <= B &&
         std::abs(x.omega_r_rad_per_s) <= kSpeedBound_rad_per_s && std::abs(x.theta_r_rad) <= 1e12;
}

/// A fault when any state is non-finite or beyond the bounds above, naming the variable.
std::optional<SimFault> check_plant_state(const PlantState<double>& x, double t_s);

class PlantSimulator {
 public:
  PlantSimulator(const PlantParams& params, IntegratorSettings settings, double J_added_kg_m2 = 0.0,
                 bool lock_speed = false);

  /// Advances by dt_s (split in equal sub-steps <= max_step_s). On a fault the state is left at the
  /// last finite value and the fault is returned; later calls return the same fault.
  std::optional<SimFault> advance(double dt_s, const PlantInput<double>& u) {
    return advance_with(dt_s, [&u](double) { return u; });
  }

  /// As advance(), with inputs that vary continuously in time: input_at(t_s) -> PlantInput<double>.
  template <typename InputAt>
  std::optional<SimFault> advance_with(double dt_s, const InputAt& input_at);

  const PlantState<double>& state() const { return x_; }
  void set_state(const PlantState<double>& x) { x_ = x; }
  double time_s() const { return t_s_; }
  void set_time(double t_s) { t_s_ = t_s; }
  const PlantConstants<double>& constants() const { return c_; }
  const PlantParams& params() const { return params_; }
  const IntegratorSettings& settings() const { return settings_; }

  double torque_N_m() const { return air_gap_torque_N_m(c_.machine, x_.i); }

 private:
  std::optional<SimFault> check(const PlantState<double>& x) const;
  long substeps(double dt_s) const;

  PlantParams params_;
  IntegratorSettings settings_;
  PlantConstants<double> c_;
  PlantState<double> x_{};
  double t_s_ = 0.0;
  std::optional<SimFault> fault_;
};

template <typename InputAt>
std::optional<SimFault> PlantSimulator::advance_with(double dt_s, const InputAt& input_at) {
  if (fault_) return fault_;
  if (!(dt_s > 0.0)) return std::nullopt;
  const long n = substeps(dt_s);
  const double h = dt_s / static_cast<double>(n);
  const auto f = [&](double t, const PlantState<double>& x) { return plant_derivative(c_, x, input_at(t)); };
  const double t0 = t_s_;
  for (long k = 0; k < n; ++k) {
    const PlantState<double> next = integrate_step(settings_.method, f, t_s_, x_, h);
    t_s_ = t0 + static_cast<double>(k + 1) * h;
    if (auto fault = check(next)) {
      fault_ = fault;
      return fault_;
    }
    x_ = next;
  }
  return std::nullopt;
}

/// Plant parameter checks beyond single-field ranges (e.g. Stribeck alternative needs Fst > 0).
std::vector<std::string> validate_plant(const PlantParams& p);

}  // namespace smc::model
