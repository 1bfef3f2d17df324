#pragma once
// A single-producer, single-consumer byte ring between an interrupt handler and the main loop (the UART
// RX ring: filled by the RX interrupt, drained by the main loop; the TX ring the other way round).
// Lock-free: the producer alone writes head_, the consumer alone writes tail_, each published with
// release and read with acquire, so neither side ever masks interrupts. Fixed capacity, no heap.
//
// Inputs/outputs: push() copies what fits and returns how much; pop() copies out what is there.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>

namespace smc::fw {

template <std::size_t kCapacity>
class ByteRing {
  static_assert(kCapacity > 0 && (kCapacity & (kCapacity - 1)) == 0, "capacity must be a power of two");
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free);

 public:
  static constexpr std::size_t capacity() noexcept { return kCapacity; }

  /// Bytes waiting (consumer's view; the producer may be adding more).
  std::size_t size() const noexcept {
    return head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire);
  }
  bool empty() const noexcept { return size() == 0; }
  /// Room left (producer's view).
  std::size_t free() const noexcept { return kCapacity - size(); }

  /// Producer: copies as much of `bytes` as fits; returns the count copied.
  std::size_t push(std::span<const std::uint8_t> bytes) noexcept {
    const std::uint32_t head = head_.load(std::memory_order_relaxed);
    const std::uint32_t tail = tail_.load(std::memory_order_acquire);
    const std::size_t room = kCapacity - (head - tail);
    const std::size_t n = bytes.size() < room ? bytes.size() : room;
    for (std::size_t i = 0; i < n; ++i) buf_[(head + i) & kMask] = bytes[i];
    head_.store(head + static_cast<std::uint32_t>(n), std::memory_order_release);
    return n;
  }
  bool push(std::uint8_t byte) noexcept { return push(std::span<const std::uint8_t>(&byte, 1)) == 1; }

  /// Consumer: copies up to out.size() bytes out; returns the count.
  std::size_t pop(std::span<std::uint8_t> out) noexcept {
    const std::uint32_t tail = tail_.load(std::memory_order_relaxed);
    const std::uint32_t head = head_.load(std::memory_order_acquire);
    const std::size_t have = head - tail;
    const std::size_t n = out.size() < have ? out.size() : have;
    for (std::size_t i = 0; i < n; ++i) out[i] = buf_[(tail + i) & kMask];
    tail_.store(tail + static_cast<std::uint32_t>(n), std::memory_order_release);
    return n;
  }
  /// Consumer: one byte into `byte`; false when empty.
  bool pop(std::uint8_t& byte) noexcept { return pop(std::span<std::uint8_t>(&byte, 1)) == 1; }

 private:
  static constexpr std::uint32_t kMask = static_cast<std::uint32_t>(kCapacity - 1);
  std::array<std::uint8_t, kCapacity> buf_{};
  std::atomic<std::uint32_t> head_{0};  ///< free-running count of bytes pushed (written by the producer)
  std::atomic<std::uint32_t> tail_{0};  ///< free-running count of bytes popped (written by the consumer)
};

}  // namespace smc::fw
