// mps2-an386 (QEMU): the board seam (hardware/firmware/board.h) minus the UART (uart.cpp). SysTick is
// the control timer; time and cycle stamps combine its tick count with its current value.
#include "hardware/firmware/board.h"

#include "hardware/firmware/boards/mps2-an386/board_private.h"
#include "hardware/firmware/cortex_m/registers.h"
#include "hardware/firmware/cortex_m/semihosting.h"

namespace smc::board {

namespace detail {
volatile bool g_wake = false;
}  // namespace detail

namespace {

using namespace smc::cortex_m;

volatile std::uint64_t g_ticks = 0;  // written by systick_isr only; read with interrupts masked
std::uint32_t g_cycles_per_tick = 0;

std::uint64_t g_last_cycles = 0;  // the largest count returned so far (see cycle_count)

// Processor cycles since init(), consistent with the tick count. With interrupts masked the count
// cannot change; if SysTick wrapped but its handler has not run yet (pending), the value read before
// the pending bit may be from either side of the wrap, so read it again: now it is after the wrap.
// QEMU (without -icount) may show the wrapped value before it sets the pending bit, which would step
// back by a tick when its host thread is descheduled at that moment: the count is held monotonic.
std::uint64_t cycle_count() noexcept {
  const std::uint32_t saved = irq_save();
  std::uint64_t ticks = g_ticks;
  std::uint32_t value = systick_cvr();
  if ((scb_icsr() & kIcsrPendStSet) != 0) {
    value = systick_cvr();
    ++ticks;
  }
  std::uint64_t count = 0;
  if (g_cycles_per_tick != 0) count = ticks * g_cycles_per_tick + (g_cycles_per_tick - 1u - value);
  if (count < g_last_cycles) count = g_last_cycles;
  g_last_cycles = count;
  irq_restore(saved);
  return count;
}

}  // namespace

bool init(std::uint32_t control_Hz) noexcept {
  if (control_Hz == 0 || detail::kCoreHz % control_Hz != 0) return false;
  const std::uint32_t cycles_per_tick = detail::kCoreHz / control_Hz;
  if (cycles_per_tick - 1u > kSysTickMaxReload || cycles_per_tick < 2) return false;
  detail::uart_init();
  g_cycles_per_tick = cycles_per_tick;
  // SysTick first in priority (0, the highest): the control tick preempts the UART handlers.
  scb_shpr3() = (scb_shpr3() & 0x00FFFFFFu) | (0x00u << 24);
  systick_rvr() = cycles_per_tick - 1u;
  systick_cvr() = 0;  // any write clears it: the first tick is a whole period from now
  systick_csr() = kSysTickCoreClock | kSysTickInterrupt | kSysTickEnable;
  return true;
}

std::uint32_t core_Hz() noexcept {
  return detail::kCoreHz;
}

std::uint64_t control_ticks() noexcept {
  const std::uint32_t saved = irq_save();
  const std::uint64_t ticks = g_ticks;
  irq_restore(saved);
  return ticks;
}

std::uint64_t time_us() noexcept {
  return cycle_count() / (detail::kCoreHz / 1'000'000u);
}

std::uint32_t cycles() noexcept {
  return static_cast<std::uint32_t>(cycle_count());
}

void idle() noexcept {
  // Send first; a budget keeps the pass short (QEMU sends a byte per register write, ~5 µs of wall
  // time each), and bytes that cannot go now leave with the next TX interrupt's wake-up.
  constexpr std::size_t kTxBudgetBytes = 256;
  if (detail::uart_drain_tx(kTxBudgetBytes)) return;  // more to send: back to the main loop first
  __asm__ volatile("cpsid i" : : : "memory");
  if (!detail::g_wake) __asm__ volatile("wfi" : : : "memory");  // a pending interrupt wakes it, masked or not
  detail::g_wake = false;
  __asm__ volatile("cpsie i" : : : "memory");  // the interrupt that woke us is taken here
}

std::size_t stack_size_bytes() noexcept {
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(__stack_top) -
                                  reinterpret_cast<std::uintptr_t>(__stack_bottom));
}

std::size_t stack_high_water_bytes() noexcept {
  const volatile std::uint32_t* p = __stack_bottom;
  while (p < __stack_top && *p == detail::kStackPaint) ++p;
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(__stack_top) -
                                  reinterpret_cast<std::uintptr_t>(p));
}

std::size_t cmdline(char* buf, std::size_t size) noexcept {
  return semihost_cmdline(buf, size);
}

void debug_write(const char* text) noexcept {
  semihost_write(text);
}

void exit(int code) noexcept {
  semihost_exit(code);
}

}  // namespace smc::board

// The control tick: count first (time_us() inside the tick then sees this tick), then the application.
extern "C" void systick_isr() noexcept {
  smc::board::g_ticks = smc::board::g_ticks + 1;
  control_tick_isr();
  smc::board::detail::g_wake = true;
}
