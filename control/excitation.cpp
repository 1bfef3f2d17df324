#include "control/excitation.h"

#include <cmath>

namespace smc::control {

#define SMC_EXCITE_ROW(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) \
  {SMC_PARAM_SPEC(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help), &ExciteParams::name},

namespace {
const FieldSpec<ExciteParams, real_t> kExciteTable[] = {SMC_EXCITE_PARAMS(SMC_EXCITE_ROW)};
constexpr real_t kTwoPi = real_t(6.283185307179586);

// Maximal-length feedback masks for a right-shifting Galois LFSR, orders 2..20 (each period is
// checked to be 2^n - 1 by tests/model/test_freq_response).
constexpr std::uint32_t kPrbsMasks[] = {0x3,    0x6,     0xC,     0x14,    0x30,   0x60,   0xB8,
                                        0x110,  0x240,   0x500,   0x829,   0x100D, 0x2015, 0x6000,
                                        0xD008, 0x12000, 0x20400, 0x40023, 0x90000};

long ticks_of(real_t span_s, real_t T_pos_s) noexcept {
  return std::lround(span_s / T_pos_s);
}
}  // namespace

std::span<const FieldSpec<ExciteParams, real_t>> excite_param_table() {
  return kExciteTable;
}

std::uint32_t prbs_mask(int order) noexcept {
  if (order < kPrbsMinOrder) order = kPrbsMinOrder;
  if (order > kPrbsMaxOrder) order = kPrbsMaxOrder;
  return kPrbsMasks[order - kPrbsMinOrder];
}

const char* check_excite(const ExciteParams& p, real_t T_pos_s) noexcept {
  const ExciteSignal sig = excite_signal(p);
  if (sig == ExciteSignal::off) return "";
  if (!(T_pos_s > real_t(0))) return "the position-tick period must be > 0";
  if (ticks_of(p.sweep_s, T_pos_s) < 2) return "excite.sweep_s must span at least two position ticks";
  if (sig == ExciteSignal::chirp) {
    if (!(p.f1_Hz > p.f0_Hz)) return "excite.f1_Hz must be above excite.f0_Hz";
    if (!(p.f1_Hz < real_t(0.5) / T_pos_s))
      return "excite.f1_Hz must be below half the position-tick rate (the Nyquist frequency)";
  }
  return "";
}

real_t excitation_at(const ExciteParams& p, ExciteState& s, real_t t_s, real_t T_pos_s) noexcept {
  const ExciteSignal sig = excite_signal(p);
  if (sig == ExciteSignal::off || !(T_pos_s > real_t(0))) return real_t(0);
  const long m = ticks_of(t_s - p.start_s, T_pos_s);
  if (m < 0 || m >= ticks_of(p.sweep_s, T_pos_s)) return real_t(0);
  if (sig == ExciteSignal::chirp) {
    const real_t tau = static_cast<real_t>(m) * T_pos_s;
    const real_t k = std::log(p.f1_Hz / p.f0_Hz) / p.sweep_s;
    return p.amplitude_A * std::sin(kTwoPi * p.f0_Hz * (std::exp(k * tau) - real_t(1)) / k);
  }
  const long per_bit = std::lround(p.prbs_bit_ticks) < 1 ? 1 : std::lround(p.prbs_bit_ticks);
  const auto bit = static_cast<std::uint32_t>(m / per_bit);
  long order = std::lround(p.prbs_order);
  order = order < kPrbsMinOrder ? kPrbsMinOrder : order > kPrbsMaxOrder ? kPrbsMaxOrder : order;
  const std::uint32_t mask = prbs_mask(static_cast<int>(order));
  if (s.lfsr == 0 || bit < s.bit) {             // the first active tick (or time went back): from the start
    s.lfsr = (std::uint32_t{1} << order) - 1u;  // all ones
    s.bit = 0;
  }
  for (; s.bit < bit; ++s.bit) {
    const std::uint32_t lsb = s.lfsr & 1u;
    s.lfsr >>= 1;
    if (lsb) s.lfsr ^= mask;
  }
  return (s.lfsr & 1u) ? p.amplitude_A : -p.amplitude_A;
}

}  // namespace smc::control
