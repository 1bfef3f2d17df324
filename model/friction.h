#pragma once
// Friction torque with five terms, eqs. 3-4 (spec section 3). Input: mechanical speed omega [rad/s].
// Output: each term and their sum [N m], all opposing motion:
//
//   T_fric = Fv w + Fw w|w| + (Fc + Fs exp(-Fst w^2)) sgn_d(w),   sgn_d(w) = w / (|w| + delta)
//
// Options (judgement calls 2, 3): literal windage Fw w^2; Stribeck exp(-(w/Fst)^2).
#include <cmath>

#include "model/plant_params.h"

namespace smc::model {

template <typename T>
struct FrictionTerms {
  T viscous_N_m{}, windage_N_m{}, coulomb_N_m{}, stribeck_N_m{};
  T total_N_m() const { return viscous_N_m + windage_N_m + coulomb_N_m + stribeck_N_m; }
};

/// Smooth sign of eq. 4.
template <typename T>
T smooth_sign(T w, T delta) {
  return w / (std::abs(w) + delta);
}

/// The parameters of friction_terms() decoded once, for callers that evaluate it every step.
template <typename T>
struct FrictionCoefficients {
  bool enabled, windage_literal, stribeck_alt;
  T F_v, F_w, F_c, F_s, F_st, delta;
};

template <typename T>
FrictionCoefficients<T> friction_coefficients(const PlantParams& p) {
  return {p.friction_enabled != 0.0,
          p.windage_literal != 0.0,
          p.stribeck_alt != 0.0,
          T(p.F_v_N_m_s_per_rad),
          T(p.F_w_N_m_s2_per_rad2),
          T(p.F_c_N_m),
          T(p.F_s_N_m),
          T(p.F_st),
          T(p.delta_fric_rad_per_s)};
}

template <typename T>
FrictionTerms<T> friction_terms(const FrictionCoefficients<T>& k, T w) {
  FrictionTerms<T> f;
  if (!k.enabled) return f;
  const T sg = smooth_sign(w, k.delta);
  f.viscous_N_m = k.F_v * w;
  f.windage_N_m = k.F_w * w * (k.windage_literal ? w : std::abs(w));
  f.coulomb_N_m = k.F_c * sg;
  const T decay = k.stribeck_alt ? std::exp(-(w / k.F_st) * (w / k.F_st)) : std::exp(-k.F_st * w * w);
  f.stribeck_N_m = k.F_s * decay * sg;
  return f;
}

template <typename T>
FrictionTerms<T> friction_terms(const PlantParams& p, T w) {
  return friction_terms(friction_coefficients<T>(p), w);
}

}  // namespace smc::model
