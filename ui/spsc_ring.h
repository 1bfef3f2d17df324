#pragma once
// A lock-free single-producer/single-consumer ring of trivially copyable items.
// The producer (simulation thread) calls push()/push_bulk(); the consumer (UI timer) calls pop_bulk().
// head_ is written only by the producer, tail_ only by the consumer; each side publishes its index
// with release and reads the other side's with acquire, so the items written before a publish are
// visible to the other thread after it observes the new index. Capacity is a power of two, so
// indices wrap by masking; the counters run freely (64-bit, they never overflow in practice).
#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>

namespace smc::ui {

template <typename T>
class SpscRing {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  /// capacity is rounded up to a power of two (at least 2).
  explicit SpscRing(std::size_t capacity)
      : cap_(std::bit_ceil(capacity < 2 ? std::size_t{2} : capacity)), mask_(cap_ - 1),
        buf_(std::make_unique<T[]>(cap_)) {}

  std::size_t capacity() const { return cap_; }

  /// Producer: false when full (nothing written).
  bool push(const T& item) {
    const std::uint64_t h = head_.load(std::memory_order_relaxed);
    if (h - tail_.load(std::memory_order_acquire) >= cap_) return false;
    buf_[h & mask_] = item;
    head_.store(h + 1, std::memory_order_release);
    return true;
  }

  /// Consumer: moves up to max items to out; returns how many.
  std::size_t pop_bulk(T* out, std::size_t max) {
    const std::uint64_t t = tail_.load(std::memory_order_relaxed);
    const std::uint64_t avail = head_.load(std::memory_order_acquire) - t;
    const std::size_t n = avail < max ? static_cast<std::size_t>(avail) : max;
    for (std::size_t k = 0; k < n; ++k) out[k] = buf_[(t + k) & mask_];
    tail_.store(t + n, std::memory_order_release);
    return n;
  }

  /// Either side: items currently queued (a snapshot).
  std::size_t size() const {
    return static_cast<std::size_t>(head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire));
  }

 private:
  const std::size_t cap_;
  const std::size_t mask_;
  std::unique_ptr<T[]> buf_;
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
};

}  // namespace smc::ui
