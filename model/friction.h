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

template <typename T>
FrictionTerms<T> friction_terms(const PlantParams& p, T w) {
  FrictionTerms<T> f;
  if (p.friction_enabled == 0.0) return f;
  const T sg = smooth_sign(w, T(p.delta_fric_rad_per_s));
  f.viscous_N_m = T(p.F_v_N_m_s_per_rad) * w;
  f.windage_N_m = T(p.F_w_N_m_s2_per_rad2) * w * (p.windage_literal != 0.0 ? w : std::abs(w));
  f.coulomb_N_m = T(p.F_c_N_m) * sg;
  const T decay =
      p.stribeck_alt != 0.0 ? std::exp(-(w / T(p.F_st)) * (w / T(p.F_st))) : std::exp(-T(p.F_st) * w * w);
  f.stribeck_N_m = T(p.F_s_N_m) * decay * sg;
  return f;
}

}  // namespace smc::model
