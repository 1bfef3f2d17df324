#include "hardware/target_stats.h"

namespace smc::hardware {

std::optional<double> cycles_to_us(std::uint32_t cycles, std::uint32_t clock_Hz) noexcept {
  if (cycles == 0 || clock_Hz == 0) return std::nullopt;
  return 1e6 * static_cast<double>(cycles) / static_cast<double>(clock_Hz);
}

std::optional<double> load_pct(std::uint32_t cycles, std::uint32_t control_Hz,
                               std::uint32_t clock_Hz) noexcept {
  if (cycles == 0 || control_Hz == 0 || clock_Hz == 0) return std::nullopt;
  return 100.0 * static_cast<double>(cycles) * static_cast<double>(control_Hz) /
         static_cast<double>(clock_Hz);
}

StatsFigures derive_figures(const protocol::TargetStats& s) noexcept {
  StatsFigures f;
  if (s.control_Hz != 0) f.tick_budget_us = 1e6 / static_cast<double>(s.control_Hz);
  f.cost_mean_us = cycles_to_us(s.cycles_mean, s.clock_Hz);
  f.cost_max_us = cycles_to_us(s.cycles_max, s.clock_Hz);
  f.cost_last_us = cycles_to_us(s.cycles_last, s.clock_Hz);
  f.load_mean_pct = load_pct(s.cycles_mean, s.control_Hz, s.clock_Hz);
  f.load_max_pct = load_pct(s.cycles_max, s.control_Hz, s.clock_Hz);
  f.jitter_max_us = cycles_to_us(s.jitter_max_cycles, s.clock_Hz);
  if (s.stack_size_bytes != 0 && s.stack_used_bytes != 0)
    f.stack_use_pct =
        100.0 * static_cast<double>(s.stack_used_bytes) / static_cast<double>(s.stack_size_bytes);
  return f;
}

const char* cycle_unit(std::uint32_t clock_Hz) noexcept {
  return clock_Hz == 1000000000u ? "ns" : "cycles";
}

}  // namespace smc::hardware
