#pragma once
// A single-producer, single-consumer queue of fixed-size records between the control interrupt and
// the main loop (telemetry samples out of the interrupt; PIL readings in, commands out). Like
// ByteRing: the producer alone writes head_, the consumer alone writes tail_, published with release
// and read with acquire; neither side masks interrupts or waits. Fixed capacity, no heap.
//
// reset() is for the hand-over between runs only, when neither side is using the queue.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace smc::fw {

template <typename T, std::size_t kCapacity>
class SpscQueue {
  static_assert(kCapacity > 0 && (kCapacity & (kCapacity - 1)) == 0, "capacity must be a power of two");
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free);

 public:
  /// Producer: false (and nothing written) when full.
  bool push(const T& item) noexcept {
    const std::uint32_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) == kCapacity) return false;
    items_[head & kMask] = item;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }
  /// Consumer: false when empty.
  bool pop(T& item) noexcept {
    const std::uint32_t tail = tail_.load(std::memory_order_relaxed);
    if (head_.load(std::memory_order_acquire) == tail) return false;
    item = items_[tail & kMask];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }
  bool empty() const noexcept {
    return head_.load(std::memory_order_acquire) == tail_.load(std::memory_order_acquire);
  }
  void reset() noexcept {
    head_.store(0, std::memory_order_relaxed);
    tail_.store(0, std::memory_order_relaxed);
  }

 private:
  static constexpr std::uint32_t kMask = static_cast<std::uint32_t>(kCapacity - 1);
  std::array<T, kCapacity> items_{};
  std::atomic<std::uint32_t> head_{0};
  std::atomic<std::uint32_t> tail_{0};
};

}  // namespace smc::fw
