#pragma once
// exp(x) and x^y (x > 0) in double without a libm call, for the simulation's per-tick paths (the
// Stribeck friction's exp, the super-twisting law's |s|^rho): glibc's exp costs about 51
// instructions a call with its wrapper and pow about 125; exp_inline about 30.
//
// Algorithm: x = (n/64) ln 2 + r with n = round(64 x / ln 2), |r| <= ln2/128 (Cody-Waite: ln2/64
// split in a 36-bit high part, so n * hi is exact, and a low part); exp(x) = 2^(n div 64) *
// 2^((n mod 64)/64) * exp(r), the middle factor from a table of the 64 correctly rounded values,
// exp(r) - 1 by its Taylor polynomial of degree 6 (truncation below 1e-19 relative). Error within
// about 1 ulp (tests/control/test_fast_exp checks it against std::exp).
// Outside |x| < 700 (overflow, underflow, subnormal results, inf, NaN) it is std::exp's.
// pow_positive(x, y) = exp(y log x): a relative error of about |y log x| 2^-53 more than pow's.
// Not for the firmware's float build (real_t float keeps std::pow and std::exp).
#include <bit>
#include <cmath>
#include <cstdint>

namespace smc::control {

namespace fast_exp_detail {
// 2^(j/64), j = 0..63, correctly rounded (computed with Python's decimal at 60 digits).
inline constexpr double kExp2Table[64] = {
    0x1.0000000000000p+0, 0x1.02c9a3e778061p+0, 0x1.059b0d3158574p+0, 0x1.0874518759bc8p+0,
    0x1.0b5586cf9890fp+0, 0x1.0e3ec32d3d1a2p+0, 0x1.11301d0125b51p+0, 0x1.1429aaea92de0p+0,
    0x1.172b83c7d517bp+0, 0x1.1a35beb6fcb75p+0, 0x1.1d4873168b9aap+0, 0x1.2063b88628cd6p+0,
    0x1.2387a6e756238p+0, 0x1.26b4565e27cddp+0, 0x1.29e9df51fdee1p+0, 0x1.2d285a6e4030bp+0,
    0x1.306fe0a31b715p+0, 0x1.33c08b26416ffp+0, 0x1.371a7373aa9cbp+0, 0x1.3a7db34e59ff7p+0,
    0x1.3dea64c123422p+0, 0x1.4160a21f72e2ap+0, 0x1.44e086061892dp+0, 0x1.486a2b5c13cd0p+0,
    0x1.4bfdad5362a27p+0, 0x1.4f9b2769d2ca7p+0, 0x1.5342b569d4f82p+0, 0x1.56f4736b527dap+0,
    0x1.5ab07dd485429p+0, 0x1.5e76f15ad2148p+0, 0x1.6247eb03a5585p+0, 0x1.6623882552225p+0,
    0x1.6a09e667f3bcdp+0, 0x1.6dfb23c651a2fp+0, 0x1.71f75e8ec5f74p+0, 0x1.75feb564267c9p+0,
    0x1.7a11473eb0187p+0, 0x1.7e2f336cf4e62p+0, 0x1.82589994cce13p+0, 0x1.868d99b4492edp+0,
    0x1.8ace5422aa0dbp+0, 0x1.8f1ae99157736p+0, 0x1.93737b0cdc5e5p+0, 0x1.97d829fde4e50p+0,
    0x1.9c49182a3f090p+0, 0x1.a0c667b5de565p+0, 0x1.a5503b23e255dp+0, 0x1.a9e6b5579fdbfp+0,
    0x1.ae89f995ad3adp+0, 0x1.b33a2b84f15fbp+0, 0x1.b7f76f2fb5e47p+0, 0x1.bcc1e904bc1d2p+0,
    0x1.c199bdd85529cp+0, 0x1.c67f12e57d14bp+0, 0x1.cb720dcef9069p+0, 0x1.d072d4a07897cp+0,
    0x1.d5818dcfba487p+0, 0x1.da9e603db3285p+0, 0x1.dfc97337b9b5fp+0, 0x1.e502ee78b3ff6p+0,
    0x1.ea4afa2a490dap+0, 0x1.efa1bee615a27p+0, 0x1.f50765b6e4540p+0, 0x1.fa7c1819e90d8p+0,
};
inline constexpr double kInvLn2N = 0x1.71547652b82fep+6;  // 64 / ln 2
inline constexpr double kLn2HiN = 0x1.62e42fefa0000p-7;   // ln 2 / 64, its high 36 bits
inline constexpr double kLn2LoN = 0x1.cf79abc9e3b3ap-46;  // ln 2 / 64 - kLn2HiN
inline constexpr double kShift = 0x1.8p52;                // x + kShift: x rounded, in the low bits
}  // namespace fast_exp_detail

/// exp(x) within about 1 ulp (std::exp outside |x| < 700).
inline double exp_inline(double x) noexcept {
  using namespace fast_exp_detail;
  if (!(std::abs(x) < 700.0)) [[unlikely]]
    return std::exp(x);
  const double shifted = x * kInvLn2N + kShift;
  const auto n =
      static_cast<std::int64_t>(std::bit_cast<std::uint64_t>(shifted) - std::bit_cast<std::uint64_t>(kShift));
  const double kd = shifted - kShift;  // n as a double
  const double r = (x - kd * kLn2HiN) - kd * kLn2LoN;
  const double q = r + r * r * (0.5 + r * (1.0 / 6 + r * (1.0 / 24 + r * (1.0 / 120 + r * (1.0 / 720)))));
  // 2^(n div 64) added to the exponent field of the table's entry (|n div 64| < 1011: normal).
  const double scale = std::bit_cast<double>(std::bit_cast<std::uint64_t>(kExp2Table[n & 63]) +
                                             (static_cast<std::uint64_t>(n >> 6) << 52));
  return scale + scale * q;
}

/// x^y for x >= 0 as exp(y log x) (x = 0 gives 0 for y > 0, as pow does).
inline double pow_positive(double x, double y) noexcept {
  return exp_inline(y * std::log(x));
}

}  // namespace smc::control
