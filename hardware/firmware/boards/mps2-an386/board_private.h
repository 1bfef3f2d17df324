#pragma once
// mps2-an386 internals shared by its start-up code, board.cpp and uart.cpp (not part of the seam).
#include <cstddef>
#include <cstdint>

extern "C" {
// Linker-script symbols (mps2-an386.ld): addresses only, never read as values.
extern std::uint32_t __data_load[];  // .data's initial values in code RAM
extern std::uint32_t __data_start[];
extern std::uint32_t __data_end[];
extern std::uint32_t __bss_start[];
extern std::uint32_t __bss_end[];
extern std::uint32_t __stack_bottom[];
extern std::uint32_t __stack_top[];

// Exception and interrupt handlers (the vector table is in startup.cpp).
void systick_isr() noexcept;
void uart0_rx_isr() noexcept;
void uart0_tx_isr() noexcept;
}

namespace smc::board::detail {

/// The word the reset handler paints the stack with (stack_high_water_bytes scans for it).
inline constexpr std::uint32_t kStackPaint = 0x5AC3A5C3u;
/// Processor clock of the mps2-an386 FPGA image (QEMU: SYSCLK_FRQ, what SysTick counts).
inline constexpr std::uint32_t kCoreHz = 25'000'000;
/// Set by every interrupt handler, cleared by idle(): the main loop has something new to look at.
extern volatile bool g_wake;

/// CMSDK UART0: registers, rings, interrupts (uart.cpp).
void uart_init() noexcept;
/// Main loop: moves up to `budget` bytes from the TX ring into the UART while it takes them; true if
/// more could be sent right now (the budget ran out first).
bool uart_drain_tx(std::size_t budget) noexcept;

}  // namespace smc::board::detail
