#include "hardware/firmware/app/uart_sink.h"

#include "hardware/firmware/board.h"

namespace smc::fw {

bool UartSink::write(std::span<const std::uint8_t> frame, bool droppable) noexcept {
  if (droppable && board::uart_tx_free() < frame.size()) {
    ++telemetry_dropped_;
    return false;
  }
  // Not droppable: the frame goes out whole, in order. The ring holds several of the largest frames,
  // so this waits only behind telemetry already queued; the control interrupt keeps ticking meanwhile.
  bool waited = false;
  while (!frame.empty()) {
    const std::size_t n = board::uart_write(frame);
    frame = frame.subspan(n);
    if (!frame.empty()) {
      waited = true;
      board::idle();
    }
  }
  if (waited) ++waits_;
  return true;
}

std::size_t UartSink::backlog() const noexcept {
  return board::uart_tx_pending();
}

}  // namespace smc::fw
