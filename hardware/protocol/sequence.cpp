#include "hardware/protocol/sequence.h"

namespace smc::protocol {

std::uint32_t SequenceTracker::on_sequence(std::uint32_t seq) noexcept {
  ++received_;
  std::uint32_t lost = 0;
  if (started_) {
    const std::uint32_t d = seq - expected_;  // unsigned: wraps modulo 2^32 by definition
    if (d != 0 && d < 0x80000000u) {
      lost = d;
      lost_ += d;
      ++gaps_;
    } else if (d != 0) {
      ++out_of_order_;
    }
  }
  started_ = true;
  expected_ = seq + 1u;
  return lost;
}

}  // namespace smc::protocol
