#pragma once
// Clarke and Park transforms, amplitude-invariant (a d-q current of 1 A is a phase peak of 1 A).
//
//   Clarke:  x_d = (2/3)(x_a - x_b/2 - x_c/2),  x_q = (x_b - x_c)/sqrt(3)       (stationary frame)
//   inverse: x_a = x_d,  x_b = -x_d/2 + (sqrt(3)/2) x_q,  x_c = -x_d/2 - (sqrt(3)/2) x_q
//   Park:    x_de = x_d cos(th) + x_q sin(th),  x_qe = -x_d sin(th) + x_q cos(th)   (frame at angle th)
//
// Header-only templates on the scalar type; no allocation, no exceptions.
#include <cmath>

namespace smc::control {

template <typename T>
struct DQ {
  T d;
  T q;
};

template <typename T>
struct ABC {
  T a;
  T b;
  T c;
};

template <typename T>
constexpr DQ<T> clarke(const ABC<T>& x) noexcept {
  return {T(2) / T(3) * (x.a - T(0.5) * x.b - T(0.5) * x.c), (x.b - x.c) / std::sqrt(T(3))};
}

template <typename T>
constexpr ABC<T> inverse_clarke(const DQ<T>& x) noexcept {
  const T k = std::sqrt(T(3)) / T(2);
  return {x.d, -T(0.5) * x.d + k * x.q, -T(0.5) * x.d - k * x.q};
}

/// Stationary -> frame at angle theta_rad (cos/sin passed in so callers can reuse them).
template <typename T>
constexpr DQ<T> park(const DQ<T>& x, T cos_th, T sin_th) noexcept {
  return {x.d * cos_th + x.q * sin_th, -x.d * sin_th + x.q * cos_th};
}

/// Frame at angle theta_rad -> stationary.
template <typename T>
constexpr DQ<T> inverse_park(const DQ<T>& x, T cos_th, T sin_th) noexcept {
  return {x.d * cos_th - x.q * sin_th, x.d * sin_th + x.q * cos_th};
}

}  // namespace smc::control
