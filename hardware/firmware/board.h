#pragma once
// The board seam: what the firmware application (app/) needs from the hardware, implemented once per
// board in boards/<board>/. Inputs: the control rate; interrupts (timer, UART). Outputs: a control
// tick in interrupt context, time stamps, UART bytes both ways, sleep, diagnostics and the exit code.
// Why a seam: the same application and target code (control/, hardware/protocol/, hardware/target/)
// runs on the emulated mps2-an386 today and on a drive's MCU later; only this file's implementation
// changes. Rules for every implementation: no heap, no exceptions, no blocking in an interrupt.
//
// Interrupt rule (see app/main.cpp): the control timer interrupt calls control_tick_isr() and nothing
// else of the application; the protocol session runs in the main loop. The UART rings are the only
// data shared between the two besides what control_tick_isr() itself publishes.
#include <cstddef>
#include <cstdint>
#include <span>

#include "control/scalar.h"

/// Defined by the application: runs in the control timer interrupt, control_Hz times a second, at the
/// highest interrupt priority (it preempts the UART interrupts). Keep it bounded.
extern "C" void control_tick_isr() noexcept;

namespace smc::board {

/// Exit code of a fault exception (HardFault, an unexpected interrupt), reported before exiting.
inline constexpr int kExitFault = 4;

// ---- Start-up -----------------------------------------------------------------------------------
/// Clocks, UART (RX and TX interrupts), and the control timer at control_Hz calling
/// control_tick_isr(). The FPU is already on (the reset handler enables it before any FP instruction).
/// Returns false, doing nothing, if the core clock is not a whole multiple of control_Hz that the
/// timer can count.
bool init(std::uint32_t control_Hz) noexcept;
/// The processor clock [Hz] (25 MHz on mps2-an386); the unit of cycles().
std::uint32_t core_Hz() noexcept;

// ---- Time ---------------------------------------------------------------------------------------
/// Control ticks since init(): incremented in the timer interrupt before control_tick_isr() runs.
std::uint64_t control_ticks() noexcept;
/// Monotonic time [µs] since init(), from the tick counter and the timer's count within the tick (no
/// wrap in practice: 64 bits). Safe in the main loop and in interrupts.
std::uint64_t time_us() noexcept;
/// A cycle stamp for execution profiling: processor-clock cycles since init(), wrapping at 2^32 (take
/// differences as std::uint32_t). Under QEMU these are virtual-time counts, not cycles: with
/// -icount shift=N every instruction advances virtual time by 2^N ns, so a difference is
/// proportional to the instructions executed (count × 40 ns = 2^N ns × instructions at 25 MHz).
std::uint32_t cycles() noexcept;

// ---- UART (the protocol link) ---------------------------------------------------------------------
/// Main loop only. Queues as much of `bytes` as fits in the TX ring; returns the count queued. Never
/// blocks. The ring is drained into the UART by idle() (mps2-an386) or by the TX interrupt or DMA (a
/// board whose UART has a FIFO): either way, call idle() in the main loop.
std::size_t uart_write(std::span<const std::uint8_t> bytes) noexcept;
/// Main loop only. Room in the TX ring [bytes].
std::size_t uart_tx_free() noexcept;
/// Main loop only. Bytes in the TX ring not yet handed to the UART (the session's backlog).
std::size_t uart_tx_pending() noexcept;
/// Main loop only. Moves up to out.size() received bytes out of the RX ring (filled by the RX
/// interrupt); returns the count.
std::size_t uart_read(std::span<std::uint8_t> out) noexcept;

struct UartCounters {
  std::uint32_t rx_bytes = 0;     ///< bytes taken from the UART by the RX interrupt
  std::uint32_t rx_dropped = 0;   ///< received bytes lost because the RX ring was full
  std::uint32_t rx_overruns = 0;  ///< hardware RX overruns (a byte arrived before the last was read)
  std::uint32_t tx_bytes = 0;     ///< bytes handed to the UART
};
UartCounters uart_counters() noexcept;

// ---- Sleep --------------------------------------------------------------------------------------
/// Main loop only. Sends queued UART bytes (a bounded chunk: returns at once if more can go), then
/// sleeps until an interrupt has happened since the previous call (returns at once if one already
/// has), without a lost wake-up: interrupts are masked while the flag is tested and the core waits
/// (cpsid i; if none yet: wfi; cpsie i), and every interrupt handler sets the flag.
void idle() noexcept;

// ---- Diagnostics --------------------------------------------------------------------------------
/// The main stack [bytes] and the most of it ever used: the stack is painted with a pattern at reset
/// and this scans for the deepest word overwritten (a lower bound if a frame skipped words).
std::size_t stack_size_bytes() noexcept;
std::size_t stack_high_water_bytes() noexcept;
/// The command line the board was started with (mps2-an386: semihosting SYS_GET_CMDLINE, set by
/// scripts/qemu-target) into buf, NUL-terminated; its length, 0 if there is none or it does not fit.
std::size_t cmdline(char* buf, std::size_t size) noexcept;
/// A line of diagnostic text to the host (mps2-an386: semihosting, QEMU's stderr). Slow; not in the
/// control interrupt.
void debug_write(const char* text) noexcept;
/// Stops the firmware with an exit code (mps2-an386: semihosting exit, QEMU exits with `code`).
[[noreturn]] void exit(int code) noexcept;

// ---- A drive's board: declared for the drive integration, NOT implemented on mps2-an386 ----------
// (which has no ADC, PWM or encoder: there the plant runs on the target or on the host). A board with
// a power stage implements these; calling one on mps2-an386 is a link error, on purpose.

/// Phase currents sampled at the PWM period's centre (the sample the current loop uses) [A].
struct PhaseCurrents {
  control::real_t a_A;
  control::real_t b_A;
  control::real_t c_A;
};
/// The latest ADC conversion of the phase currents, scaled and offset-corrected; false if none is new
/// since the previous call (the control tick then reuses the last one). Control interrupt only.
bool adc_read_phase_currents(PhaseCurrents& out) noexcept;
/// Duty cycles of the three half-bridges in [0, 1], applied at the next PWM period (shadow registers).
/// Control interrupt only.
void pwm_write_duty(control::real_t a, control::real_t b, control::real_t c) noexcept;
/// Turns the power stage's gate drivers off at once (faults, end of run); also safe from any context.
void pwm_disable() noexcept;
/// The incremental encoder's counter (quadrature counts, wrapping; 4 × lines per revolution).
std::int32_t encoder_count() noexcept;

}  // namespace smc::board
