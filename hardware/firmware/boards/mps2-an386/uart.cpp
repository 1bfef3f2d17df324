// mps2-an386: CMSDK APB UART0 at 0x40004000 (RX interrupt IRQ 0, TX interrupt IRQ 1), the protocol
// link; under QEMU its serial port (scripts/qemu-target puts it on TCP). One-byte holding registers
// both ways, so the rings do the buffering: RX filled by the RX interrupt; TX drained by the main loop
// (board::idle), in bounded chunks, while the holding register takes bytes — the TX interrupt only
// wakes the main loop when it empties. Why not drain TX in the interrupt: under QEMU a byte leaves at
// once and the interrupt is pending again immediately, so an interrupt-driven drain would hold the
// main loop (the session) off for as long as the ring has bytes (~50 ms for 8 KiB over TCP).
#include "hardware/firmware/board.h"
#include "hardware/firmware/boards/mps2-an386/board_private.h"
#include "hardware/firmware/byte_ring.h"
#include "hardware/firmware/cortex_m/registers.h"

namespace smc::board {

namespace {

using namespace smc::cortex_m;

constexpr std::uintptr_t kUart0 = 0x40004000;
volatile std::uint32_t& uart_data() noexcept {
  return reg<kUart0 + 0x00>();
}
volatile std::uint32_t& uart_state() noexcept {
  return reg<kUart0 + 0x04>();
}
volatile std::uint32_t& uart_ctrl() noexcept {
  return reg<kUart0 + 0x08>();
}
volatile std::uint32_t& uart_intclear() noexcept {
  return reg<kUart0 + 0x0C>();
}  // INTSTATUS, W1C
volatile std::uint32_t& uart_bauddiv() noexcept {
  return reg<kUart0 + 0x10>();
}
constexpr std::uint32_t kStateTxFull = 1u << 0;
constexpr std::uint32_t kStateRxFull = 1u << 1;
constexpr std::uint32_t kStateRxOverrun = 1u << 3;
constexpr std::uint32_t kCtrlTxEnable = 1u << 0;
constexpr std::uint32_t kCtrlRxEnable = 1u << 1;
constexpr std::uint32_t kCtrlTxInterrupt = 1u << 2;
constexpr std::uint32_t kCtrlRxInterrupt = 1u << 3;
constexpr std::uint32_t kIntTx = 1u << 0;
constexpr std::uint32_t kIntRx = 1u << 1;
constexpr unsigned kIrqRx = 0;
constexpr unsigned kIrqTx = 1;
// 1 Mbaud: BAUDDIV = 25; the UART does not transmit below 16. (QEMU does not pace bytes by it.)
constexpr std::uint32_t kBaud = 1'000'000;
constexpr std::uint8_t kUartPriority = 0x80;  // below SysTick (0)

// TX: the largest frame (1034 bytes) several times over, so a reply queues behind telemetry.
fw::ByteRing<8192> g_tx;
// RX: the host sends little (commands, heartbeats); one frame and some.
fw::ByteRing<2048> g_rx;
UartCounters g_counters;  // rx_* written by the RX handler, tx_bytes by the main loop

}  // namespace

namespace detail {

void uart_init() noexcept {
  uart_ctrl() = 0;
  uart_bauddiv() = kCoreHz / kBaud;
  uart_intclear() = 0xFu;
  uart_ctrl() = kCtrlTxEnable | kCtrlRxEnable | kCtrlTxInterrupt | kCtrlRxInterrupt;
  nvic_set_priority(kIrqRx, kUartPriority);
  nvic_set_priority(kIrqTx, kUartPriority);
  nvic_enable(kIrqRx);
  nvic_enable(kIrqTx);
}

bool uart_drain_tx(std::size_t budget) noexcept {
  std::uint8_t byte;
  for (; budget > 0 && (uart_state() & kStateTxFull) == 0 && g_tx.pop(byte); --budget) {
    uart_data() = byte;
    ++g_counters.tx_bytes;
  }
  return !g_tx.empty() && (uart_state() & kStateTxFull) == 0;
}

}  // namespace detail

std::size_t uart_write(std::span<const std::uint8_t> bytes) noexcept {
  return g_tx.push(bytes);
}

std::size_t uart_tx_free() noexcept {
  return g_tx.free();
}

std::size_t uart_tx_pending() noexcept {
  return g_tx.size();
}

std::size_t uart_read(std::span<std::uint8_t> out) noexcept {
  return g_rx.pop(out);
}

UartCounters uart_counters() noexcept {
  const std::uint32_t saved = irq_save();
  const UartCounters c = g_counters;
  irq_restore(saved);
  return c;
}

}  // namespace smc::board

extern "C" void uart0_rx_isr() noexcept {
  using namespace smc::board;
  uart_intclear() = kIntRx;  // first: a byte arriving while we drain raises it again
  const std::uint32_t state = uart_state();
  if ((state & kStateRxOverrun) != 0) {
    uart_state() = kStateRxOverrun;  // W1C
    ++g_counters.rx_overruns;
  }
  while ((uart_state() & kStateRxFull) != 0) {
    const auto byte = static_cast<std::uint8_t>(uart_data());
    ++g_counters.rx_bytes;
    if (!g_rx.push(byte)) ++g_counters.rx_dropped;
  }
  detail::g_wake = true;
}

// The holding register is empty: wake the main loop to send the next bytes.
extern "C" void uart0_tx_isr() noexcept {
  using namespace smc::board;
  uart_intclear() = kIntTx;
  detail::g_wake = true;
}
