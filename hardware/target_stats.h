#pragma once
// Figures derived from one STATS answer (protocol::TargetStats), for the Target panel and smc-link.
//
//   input:  a TargetStats as the target sent it (cycle counts at clock_Hz; 0 = "cannot measure")
//   output: StatsFigures: load [%], cost per control tick [µs], jitter [µs], stack use [%];
//           std::nullopt where an input the figure needs is 0, i.e. not reported by this target
//
// load = cycles * control_Hz / clock_Hz * 100: the share of the control period the interrupt takes.
// Under QEMU's -icount the "cycles" are instructions, so the load is that of a core running one
// instruction per clock, not of real silicon (where caches, wait states and the FPU add cycles).
// Qt-free, no allocation.
#include <cstdint>
#include <optional>

#include "hardware/protocol/messages.h"

namespace smc::hardware {

struct StatsFigures {
  std::optional<double> tick_budget_us;  ///< 1e6 / control_Hz: the time one control tick may take
  std::optional<double> cost_mean_us;    ///< cycles_mean / clock_Hz
  std::optional<double> cost_max_us;
  std::optional<double> cost_last_us;
  std::optional<double> load_mean_pct;  ///< cost_mean / tick budget * 100
  std::optional<double> load_max_pct;   ///< cost_max / tick budget * 100 (> 100: an overrun)
  std::optional<double> jitter_max_us;  ///< largest lateness of an interrupt's start
  std::optional<double> stack_use_pct;  ///< stack_used_bytes / stack_size_bytes * 100
};

/// Time in µs of `cycles` counts at `clock_Hz`; nullopt if either is 0 (not reported).
std::optional<double> cycles_to_us(std::uint32_t cycles, std::uint32_t clock_Hz) noexcept;

/// Share in % of the control period that `cycles` take; nullopt if any input is 0.
std::optional<double> load_pct(std::uint32_t cycles, std::uint32_t control_Hz,
                               std::uint32_t clock_Hz) noexcept;

/// All figures of `s`. A jitter of 0 counts as not reported: a target that measures it always sees
/// a few cycles of interrupt entry; one without a control interrupt (smc-target) sends 0.
StatsFigures derive_figures(const protocol::TargetStats& s) noexcept;

/// "ns" for a 1 GHz counter (smc-target's wall clock), else "cycles": the unit of the cycle fields.
const char* cycle_unit(std::uint32_t clock_Hz) noexcept;

}  // namespace smc::hardware
