#pragma once
// Fixed-step explicit integrators over any state type X with `x + y`, `scalar * x` and X::scalar.
//
//   rk4:  classical 4th-order Runge-Kutta; for the core-loss plant it is stable only for
//         h < 2.785/|lambda_max| ~ 21 us (lambda_max ~ -1.33e5 1/s, spec section 1).
//   heun: 2nd-order (explicit trapezoid); stable for h < 2/|lambda_max| ~ 15 us.
//
// f(t, x) returns dx/dt. A held input (an inverter's zero-order hold) simply ignores t; a continuous
// supply (a sinusoidal source) uses it, so the method keeps its full order.
namespace smc::model {

enum class Method { rk4, heun };

inline constexpr double kRk4StabilityBound = 2.785293563405282;  ///< |h lambda| on the real axis
inline constexpr double kHeunStabilityBound = 2.0;

template <typename X, typename F>
X rk4_step(const F& f, double t, const X& x, double h) {
  using T = typename X::scalar;
  const X k1 = f(t, x);
  const X k2 = f(t + 0.5 * h, x + T(0.5 * h) * k1);
  const X k3 = f(t + 0.5 * h, x + T(0.5 * h) * k2);
  const X k4 = f(t + h, x + T(h) * k3);
  return x + T(h / 6.0) * (k1 + T(2) * k2 + T(2) * k3 + k4);
}

template <typename X, typename F>
X heun_step(const F& f, double t, const X& x, double h) {
  using T = typename X::scalar;
  const X k1 = f(t, x);
  const X k2 = f(t + h, x + T(h) * k1);
  return x + T(0.5 * h) * (k1 + k2);
}

template <typename X, typename F>
X integrate_step(Method m, const F& f, double t, const X& x, double h) {
  return m == Method::rk4 ? rk4_step(f, t, x, h) : heun_step(f, t, x, h);
}

inline double stability_bound(Method m) {
  return m == Method::rk4 ? kRk4StabilityBound : kHeunStabilityBound;
}

}  // namespace smc::model
