#pragma once
// The session's ByteSink on the board's UART TX ring (main loop only). TELEMETRY frames are dropped
// whole when the ring lacks room (counted; the session consumes their sequence numbers, so the host
// counts the loss); every other frame waits for room in board::idle() (which sends queued bytes).
#include <cstdint>
#include <span>

#include "hardware/target/session.h"

namespace smc::fw {

class UartSink final : public target::ByteSink {
 public:
  bool write(std::span<const std::uint8_t> frame, bool droppable) noexcept override;
  std::size_t backlog() const noexcept override;

  std::uint32_t telemetry_dropped() const noexcept { return telemetry_dropped_; }
  std::uint32_t waits() const noexcept { return waits_; }  ///< times a frame had to wait for room

 private:
  std::uint32_t telemetry_dropped_ = 0;
  std::uint32_t waits_ = 0;
};

}  // namespace smc::fw
