#pragma once
// Lost-frame accounting from the telemetry sequence number (a u32 that wraps 0xFFFFFFFF -> 0).
//
// For each received sequence number s, with e the one expected next: d = (s - e) mod 2^32.
// d = 0: in order. 0 < d < 2^31: d frames were lost (counted, never interpolated). d >= 2^31: s is
// behind (a duplicate, or the target restarted its numbering): counted as out of order and tracking
// resumes from s. The first number after construction or reset() only sets e.
#include <cstdint>

namespace smc::protocol {

class SequenceTracker {
 public:
  /// Records `seq`; returns the number of frames lost just before it (0 when in order or behind).
  std::uint32_t on_sequence(std::uint32_t seq) noexcept;
  /// Forgets the expected number (call at the start of each run); the counters are kept.
  void restart() noexcept { started_ = false; }
  /// Forgets everything.
  void reset() noexcept { *this = SequenceTracker{}; }

  std::uint64_t received() const noexcept { return received_; }
  std::uint64_t lost() const noexcept { return lost_; }
  std::uint64_t gaps() const noexcept { return gaps_; }  ///< gap events (runs of lost frames)
  std::uint64_t out_of_order() const noexcept { return out_of_order_; }

 private:
  bool started_ = false;
  std::uint32_t expected_ = 0;
  std::uint64_t received_ = 0;
  std::uint64_t lost_ = 0;
  std::uint64_t gaps_ = 0;
  std::uint64_t out_of_order_ = 0;
};

}  // namespace smc::protocol
