#pragma once
// Heap-free exact discretisation of the electrical equations (eq. 1) for a target: the on-target
// form of ExpStepper's tables (model/exp_stepper.h), header-only, templated on the scalar T.
//
// Inputs:  the machine (PlantParams), the step h [s], the grid spacing d_omega of the electrical
//          speed [rad/s] and the largest electrical speed the run is expected to reach [rad/s].
// Output:  the currents one step later for a voltage held over the step and a frozen omega_re:
//   x_{n+1} = Phi(omega_re) x_n + Gamma(omega_re) v,  [Phi | Gamma] = top rows of exp(M h),
//   M = [[A(omega_re), B], [0, 0]], x = (i_s, i_r, i_m), v = v_s as complex d + jq vectors.
// The stationary-frame equations are rotation invariant, so A is a complex 3x3 matrix and
// [Phi | Gamma] a complex 3x4 one, stored exactly as ExpStepper::Node: element (r, c), rows and
// columns s, r, m and then the voltage column, is (re, im) at index 2 * (4 r + c).
// Node k sits at omega_re = k d_omega; between nodes the entries are interpolated linearly,
//   z(pos) = z_k + f (z_{k+1} - z_k),  k = floor(pos), f = pos - k,  pos = omega_re / d_omega,
// the same numbers as ExpStepper::advance_currents up to rounding (T = double agrees with the desktop
// to ~1e-15 relative): the desktop forms z x + f (dz x), whose chain is shorter on an out-of-order
// core; (z + f dz) x here takes 54 fewer flops, which is what counts on an in-order target.
//
// The matrix exponential is our own: scaling and squaring with a diagonal Pade approximant
// (Higham 2005), degree 13 when computed in double, degree 7 in single precision (each with its
// own backward-error threshold theta_m), on 4x4 complex matrices.
//
// Storage: a FIXED-capacity std::array of nodes over the contiguous range k_lo..k_hi chosen by
// build() from the largest expected speed; only nodes are stored (24 numbers each) and the cell in
// use keeps its 24 increments, recomputed when the speed crosses a node.
// PhiMinusI (the default for a scalar narrower than double): the three diagonal entries of Phi are
// stored less one and the step adds x back, x_{n+1} = x_n + (Phi - I) x_n + Gamma v. Why: those
// entries are ~0.998 (the rotor mode), and a rounding error e there shows in the currents as about
// e / (1 - 0.998); stored as ~-0.002 they carry ~500 times less absolute rounding. In float this
// makes the plant 3-8 times closer to the double one (measured in the tests); T = double keeps the
// desktop's form and its operations exactly.
// Out of range (policy chosen at build):
//   OutOfRange::compute (default): the missing node is computed in the tick, in T, into a small
//     cache of kFallbackNodes nodes; the step stays exact, only slower (one 4x4 complex exponential
//     per new node) and the count says it happened. Why: a plant that silently runs with the wrong
//     back-EMF would be worse than a late tick, and the speed moves by far less than one grid step
//     per tick, so a cell change costs at most one or two nodes.
//   OutOfRange::clamp: pos is clamped to the table (the edge node's matrices are used) and counted:
//     a constant step time, for a caller that prefers it and watches the counter.
//   A non-finite or absurd speed (|pos| >= 1e9) gives NaN currents, as the desktop stepper does.
// Build cost: one 4x4 complex exponential per node (~5000 flops), computed in double by default
// (build is off the tick: before a run; on a Cortex-M4F that is soft-float, roughly a second for
// 401 nodes). T = float then stores each entry rounded once; build<float>() is the fast
// alternative, but its nodes are ~1e-6 off and the plant then ~100 times further from the double
// one (see the tests).
// RAM: Capacity * 24 * sizeof(T) for the nodes + (48 + kFallbackNodes * 25) * sizeof(T) + ~64 B.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "model/machine.h"

namespace smc::model {

namespace embedded_detail {

template <typename C>
struct Cx {
  C re, im;
};
template <typename C>
constexpr Cx<C> operator+(Cx<C> a, Cx<C> b) {
  return {a.re + b.re, a.im + b.im};
}
template <typename C>
constexpr Cx<C> operator-(Cx<C> a, Cx<C> b) {
  return {a.re - b.re, a.im - b.im};
}
// Plain product: std::complex would add the C99 Annex G NaN recovery (a libgcc call per product).
template <typename C>
constexpr Cx<C> operator*(Cx<C> a, Cx<C> b) {
  return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}
template <typename C>
constexpr Cx<C> scale(C k, Cx<C> a) {
  return {k * a.re, k * a.im};
}
template <typename C>
C abs1(Cx<C> a) {  // |re| + |im| >= |a|: bounds the norm without a square root
  return std::abs(a.re) + std::abs(a.im);
}

template <typename C>
using CMat4 = std::array<std::array<Cx<C>, 4>, 4>;

template <typename C>
CMat4<C> mul(const CMat4<C>& a, const CMat4<C>& b) {
  CMat4<C> r{};
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 4; ++j) {
      Cx<C> s{C(0), C(0)};
      for (std::size_t k = 0; k < 4; ++k) s = s + a[i][k] * b[k][j];
      r[i][j] = s;
    }
  return r;
}

// sum_k c_k P_k + c_I I
template <typename C>
CMat4<C> combo(C c2, const CMat4<C>& P2, C c4, const CMat4<C>& P4, C c6, const CMat4<C>& P6, C cI) {
  CMat4<C> r{};
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 4; ++j) {
      r[i][j] = scale(c2, P2[i][j]) + scale(c4, P4[i][j]) + scale(c6, P6[i][j]);
      if (i == j) r[i][j].re += cI;
    }
  return r;
}

template <typename C>
CMat4<C> add(const CMat4<C>& a, const CMat4<C>& b) {
  CMat4<C> r{};
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 4; ++j) r[i][j] = a[i][j] + b[i][j];
  return r;
}

/// Solves P X = Q (4x4 complex) by Gaussian elimination with partial pivoting; Q becomes X.
template <typename C>
void solve(CMat4<C> P, CMat4<C>& Q) {
  for (std::size_t c = 0; c < 4; ++c) {
    std::size_t piv = c;
    for (std::size_t r = c + 1; r < 4; ++r)
      if (abs1(P[r][c]) > abs1(P[piv][c])) piv = r;
    if (piv != c) {
      const auto tp = P[c];
      P[c] = P[piv];
      P[piv] = tp;
      const auto tq = Q[c];
      Q[c] = Q[piv];
      Q[piv] = tq;
    }
    // 1 / pivot = conj(p) / |p|^2
    const Cx<C> p = P[c][c];
    const C n2 = p.re * p.re + p.im * p.im;
    const Cx<C> inv{p.re / n2, -p.im / n2};
    for (std::size_t r = c + 1; r < 4; ++r) {
      const Cx<C> m = P[r][c] * inv;
      for (std::size_t j = c; j < 4; ++j) P[r][j] = P[r][j] - m * P[c][j];
      for (std::size_t j = 0; j < 4; ++j) Q[r][j] = Q[r][j] - m * Q[c][j];
    }
  }
  for (std::size_t c = 4; c-- > 0;) {
    const Cx<C> p = P[c][c];
    const C n2 = p.re * p.re + p.im * p.im;
    const Cx<C> inv{p.re / n2, -p.im / n2};
    for (std::size_t j = 0; j < 4; ++j) {
      Cx<C> s = Q[c][j];
      for (std::size_t k = c + 1; k < 4; ++k) s = s - P[c][k] * Q[k][j];
      Q[c][j] = s * inv;
    }
  }
}

}  // namespace embedded_detail

/// exp(A) of a 4x4 complex matrix: scaling and squaring, diagonal Pade of degree 13 (theta =
/// 5.37, for a 53-bit C) or 7 (theta = 3.93, for a 24-bit C), Paterson-Stockmeyer evaluation.
template <typename C>
embedded_detail::CMat4<C> complex_expm4(embedded_detail::CMat4<C> A) {
  using namespace embedded_detail;
  constexpr bool wide = std::numeric_limits<C>::digits > 24;
  const C theta = wide ? C(5.371920351148152) : C(3.925724783138660);
  C norm = C(0);  // L1 norm bound (largest column sum)
  for (std::size_t j = 0; j < 4; ++j) {
    C s = C(0);
    for (std::size_t i = 0; i < 4; ++i) s += abs1(A[i][j]);
    if (s > norm) norm = s;
  }
  int squarings = 0;
  C k = C(1);
  while (norm * k > theta && squarings < 64) {
    k *= C(0.5);
    ++squarings;
  }
  for (auto& row : A)
    for (auto& e : row) e = scale(k, e);
  const CMat4<C> A2 = mul(A, A), A4 = mul(A2, A2), A6 = mul(A4, A2);
  CMat4<C> U{}, V{};
  if constexpr (wide) {
    const C b[] = {C(64764752532480000.0),
                   C(32382376266240000.0),
                   C(7771770303897600.0),
                   C(1187353796428800.0),
                   C(129060195264000.0),
                   C(10559470521600.0),
                   C(670442572800.0),
                   C(33522128640.0),
                   C(1323241920.0),
                   C(40840800.0),
                   C(960960.0),
                   C(16380.0),
                   C(182.0),
                   C(1.0)};
    const CMat4<C> u_hi = mul(A6, combo(b[9], A2, b[11], A4, b[13], A6, C(0)));
    U = mul(A, add(u_hi, combo(b[3], A2, b[5], A4, b[7], A6, b[1])));
    const CMat4<C> v_hi = mul(A6, combo(b[8], A2, b[10], A4, b[12], A6, C(0)));
    V = add(v_hi, combo(b[2], A2, b[4], A4, b[6], A6, b[0]));
  } else {
    const C b[] = {C(17297280.0), C(8648640.0), C(1995840.0), C(277200.0),
                   C(25200.0),    C(1512.0),    C(56.0),      C(1.0)};
    U = mul(A, combo(b[3], A2, b[5], A4, b[7], A6, b[1]));
    V = combo(b[2], A2, b[4], A4, b[6], A6, b[0]);
  }
  // r(A) = (V - U)^-1 (V + U)
  CMat4<C> P{}, E{};
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 4; ++j) {
      P[i][j] = V[i][j] - U[i][j];
      E[i][j] = V[i][j] + U[i][j];
    }
  solve(P, E);
  for (int s = 0; s < squarings; ++s) E = mul(E, E);
  return E;
}

/// [Phi | Gamma] at electrical speed omega_re for the step h, computed in C, in the node layout.
/// A and B come from machine_derivative (one definition of eq. 1): it is linear in the currents
/// and the voltage at a fixed speed, so a unit d-component of one complex input gives a column.
template <typename C>
std::array<C, 24> exact_step_node(const MachineConstants<C>& mc, C omega_re_rad_per_s, C h_s) {
  using namespace embedded_detail;
  CMat4<C> M{};
  for (std::size_t c = 0; c < 4; ++c) {
    MachineCurrents<C> e{};
    C v_d = C(0);
    if (c == 0) e.i_ds_A = C(1);
    if (c == 1) e.i_dr_A = C(1);
    if (c == 2) e.i_dm_A = C(1);
    if (c == 3) v_d = C(1);
    const MachineCurrents<C> d = machine_derivative(mc, e, v_d, C(0), omega_re_rad_per_s);
    M[0][c] = {h_s * d.i_ds_A, h_s * d.i_qs_A};
    M[1][c] = {h_s * d.i_dr_A, h_s * d.i_qr_A};
    M[2][c] = {h_s * d.i_dm_A, h_s * d.i_qm_A};
  }
  const CMat4<C> E = complex_expm4(M);
  std::array<C, 24> z{};
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t c = 0; c < 4; ++c) {
      z[2 * (4 * r + c)] = E[r][c].re;
      z[2 * (4 * r + c) + 1] = E[r][c].im;
    }
  return z;
}

enum class OutOfRange : std::uint8_t { compute, clamp };

/// Nodes of the paper machine's default table: +-50 rad/s electrical (+-25 rad/s mechanical, twice
/// the reference's 12.1 rad/s peak) at 0.25 rad/s.
inline constexpr std::size_t kPaperTableNodes = 401;

template <typename T, std::size_t Capacity = kPaperTableNodes,
          bool PhiMinusI = (std::numeric_limits<T>::digits < 53)>
class ExactStepTable {
 public:
  static_assert(Capacity >= 2, "a table needs at least one cell");
  static constexpr std::size_t kFallbackNodes = 4;
  static constexpr bool kPhiMinusI = PhiMinusI;
  using Node = std::array<T, 24>;

  /// Builds nodes k_lo..k_hi, k_hi = -k_lo = ceil(omega_re_max / d_omega) (so every speed up to
  /// omega_re_max in magnitude lies in a stored cell), computing in C. Returns false, leaving the
  /// table empty, if h, d_omega or omega_re_max is not positive and finite or the nodes exceed
  /// Capacity. Not for the tick: Capacity exponentials.
  template <typename C = double>
  [[nodiscard]] bool build(const PlantParams& p, double h_s, double omega_re_max_rad_per_s,
                           double d_omega_re_rad_per_s = 0.25, OutOfRange policy = OutOfRange::compute) {
    count_ = 0;
    if (!(h_s > 0.0 && d_omega_re_rad_per_s > 0.0 && omega_re_max_rad_per_s >= 0.0) ||
        !(h_s < 1.0 && omega_re_max_rad_per_s / d_omega_re_rad_per_s < 1e8))
      return false;
    const double half_span = std::ceil(omega_re_max_rad_per_s / d_omega_re_rad_per_s);
    if (2.0 * half_span + 1.0 > static_cast<double>(Capacity)) return false;
    const auto kmax = static_cast<std::int32_t>(half_span);
    mc_ = machine_constants<T>(p);
    h_ = T(h_s);
    d_omega_ = T(d_omega_re_rad_per_s);
    k_lo_ = -kmax;
    policy_ = policy;
    const MachineConstants<C> mc = machine_constants<C>(p);
    for (std::int32_t k = k_lo_; k <= kmax; ++k) {
      const std::array<C, 24> z = exact_step_node(mc, C(k) * C(d_omega_re_rad_per_s), C(h_s));
      Node& n = nodes_[static_cast<std::size_t>(k - k_lo_)];
      for (std::size_t j = 0; j < 24; ++j) n[j] = T(z[j]);
      if constexpr (PhiMinusI)
        for (std::size_t r = 0; r < 3; ++r) n[diag(r)] = T(z[diag(r)] - C(1));  // before rounding to T
    }
    count_ = static_cast<std::size_t>(2 * kmax + 1);
    reset_caches();
    return true;
  }

  /// The electrical step at grid position pos = omega_re / d_omega (ExpStepper::advance_currents).
  void advance(MachineCurrents<T>& i, T pos, T v_ds_V, T v_qs_V) {
    if (!(std::abs(pos) < T(1e9)) || count_ == 0) {  // a diverged speed: the currents fail
      const T nan = std::numeric_limits<T>::quiet_NaN();
      i = {nan, nan, nan, nan, nan, nan};
      return;
    }
    std::int32_t k = floor_i32(pos);
    if (k == k_hi() && pos == T(k)) k = k_hi() - 1;  // the last node itself: f = 1 in the last cell
    if (k < k_lo_ || k >= k_hi()) {
      ++out_of_range_steps_;
      if (policy_ == OutOfRange::clamp) {
        const T lo = T(k_lo_), hi = T(k_hi());
        pos = pos < lo ? lo : (pos > hi ? hi : pos);
        k = pos < hi ? floor_i32(pos) : k_hi() - 1;
      }
    }
    const T f = pos - T(k);
    if (!cell_valid_ || k != cell_k_) load_cell(k);
    // y_r = sum_c (z + f dz)_rc x_c on complex numbers: p = z + f dz = (a, b),
    // (a + jb)(u + jv) = (a u - b v) + j (b u + a v); rows sum p u and p v pairwise.
    const T xs[8] = {i.i_ds_A, i.i_qs_A, i.i_dr_A, i.i_qr_A, i.i_dm_A, i.i_qm_A, v_ds_V, v_qs_V};
    T y[6];
    for (std::size_t r = 0; r < 3; ++r) {
      const T* z = cell_z_.data() + 8 * r;
      const T* dz = cell_dz_.data() + 8 * r;
      T pr[4], pi[4];
      for (std::size_t c = 0; c < 4; ++c) {
        pr[c] = z[2 * c] + f * dz[2 * c];
        pi[c] = z[2 * c + 1] + f * dz[2 * c + 1];
      }
      const T su_re = (pr[0] * xs[0] + pr[1] * xs[2]) + (pr[2] * xs[4] + pr[3] * xs[6]);
      const T su_im = (pi[0] * xs[0] + pi[1] * xs[2]) + (pi[2] * xs[4] + pi[3] * xs[6]);
      const T sv_re = (pr[0] * xs[1] + pr[1] * xs[3]) + (pr[2] * xs[5] + pr[3] * xs[7]);
      const T sv_im = (pi[0] * xs[1] + pi[1] * xs[3]) + (pi[2] * xs[5] + pi[3] * xs[7]);
      y[2 * r] = su_re - sv_im;
      y[2 * r + 1] = su_im + sv_re;
    }
    if constexpr (PhiMinusI)
      i = {xs[0] + y[0], xs[1] + y[1], xs[2] + y[2], xs[3] + y[3], xs[4] + y[4], xs[5] + y[5]};
    else
      i = {y[0], y[1], y[2], y[3], y[4], y[5]};
  }

  /// The electrical step at an electrical speed (tests, or a caller with a frozen speed).
  void step_electrical(MachineCurrents<T>& i, T omega_re_rad_per_s, T v_ds_V, T v_qs_V) {
    advance(i, omega_re_rad_per_s / d_omega_, v_ds_V, v_qs_V);
  }

  bool built() const { return count_ != 0; }
  static constexpr std::size_t capacity() { return Capacity; }
  std::size_t size() const { return count_; }  ///< nodes stored
  std::int32_t first_node() const { return k_lo_; }
  std::int32_t last_node() const { return k_hi(); }
  /// Electrical speeds whose cells are stored: [first_node, last_node] * d_omega [rad/s].
  T omega_re_min_rad_per_s() const { return T(k_lo_) * d_omega_; }
  T omega_re_max_rad_per_s() const { return T(k_hi()) * d_omega_; }
  T d_omega_re_rad_per_s() const { return d_omega_; }
  T step_s() const { return h_; }
  OutOfRange policy() const { return policy_; }
  const MachineConstants<T>& machine() const { return mc_; }
  /// A stored node (k in [first_node, last_node]), with Phi's diagonal less one if kPhiMinusI.
  const Node& node(std::int32_t k) const { return nodes_[static_cast<std::size_t>(k - k_lo_)]; }
  /// A stored node as [Phi | Gamma] (ExpStepper::Node's meaning).
  Node phi_gamma(std::int32_t k) const {
    Node z = node(k);
    if constexpr (PhiMinusI)
      for (std::size_t r = 0; r < 3; ++r) z[diag(r)] += T(1);
    return z;
  }

  /// Steps whose cell was not in the table (computed on the fly or clamped, by policy).
  std::uint32_t out_of_range_steps() const { return out_of_range_steps_; }
  /// Nodes computed in the tick (policy compute): each is one exponential's worth of time.
  std::uint32_t nodes_computed_on_the_fly() const { return fallback_computed_; }
  void clear_counters() {
    out_of_range_steps_ = 0;
    fallback_computed_ = 0;
  }

  /// Bytes of the whole object (the nodes dominate).
  static constexpr std::size_t ram_bytes() { return sizeof(ExactStepTable); }

 private:
  struct FallbackNode {
    std::int32_t k;
    Node z;
  };

  std::int32_t k_hi() const { return k_lo_ + static_cast<std::int32_t>(count_) - 1; }
  static constexpr std::size_t diag(std::size_t r) { return 2 * (4 * r + r); }  // re of Phi(r, r)

  // floor(x) by truncation for |x| < 2^31: no libm call.
  static std::int32_t floor_i32(T x) {
    const auto k = static_cast<std::int32_t>(x);
    return T(k) > x ? k - 1 : k;
  }

  void reset_caches() {
    cell_valid_ = false;
    fallback_used_ = 0;
    fallback_next_ = 0;
    clear_counters();
  }

  const Node& node_any(std::int32_t k) {
    if (k >= k_lo_ && k <= k_hi()) return node(k);
    for (std::size_t j = 0; j < fallback_used_; ++j)
      if (fallback_[j].k == k) return fallback_[j].z;
    // Round-robin replacement: the node of the current cell that is not being replaced is the
    // most recent one, and the cache holds two cells.
    FallbackNode& slot = fallback_[fallback_next_];
    fallback_next_ = (fallback_next_ + 1) % kFallbackNodes;
    if (fallback_used_ < kFallbackNodes) ++fallback_used_;
    slot.k = k;
    slot.z = exact_step_node<T>(mc_, T(k) * d_omega_, h_);
    if constexpr (PhiMinusI)
      for (std::size_t r = 0; r < 3; ++r) slot.z[diag(r)] -= T(1);
    ++fallback_computed_;
    return slot.z;
  }

  void load_cell(std::int32_t k) {
    const Node& a = node_any(k);
    cell_z_ = a;  // copied before the next look-up may reuse a's fallback slot
    const Node& b = node_any(k + 1);
    for (std::size_t j = 0; j < 24; ++j) cell_dz_[j] = b[j] - cell_z_[j];
    cell_k_ = k;
    cell_valid_ = true;
  }

  std::array<Node, Capacity> nodes_{};
  std::array<T, 24> cell_z_{};
  std::array<T, 24> cell_dz_{};
  std::array<FallbackNode, kFallbackNodes> fallback_{};
  MachineConstants<T> mc_{};
  T h_{};
  T d_omega_{};
  std::size_t count_ = 0;
  std::size_t fallback_used_ = 0;
  std::size_t fallback_next_ = 0;
  std::int32_t k_lo_ = 0;
  std::int32_t cell_k_ = 0;
  std::uint32_t out_of_range_steps_ = 0;
  std::uint32_t fallback_computed_ = 0;
  OutOfRange policy_ = OutOfRange::compute;
  bool cell_valid_ = false;
};

}  // namespace smc::model
