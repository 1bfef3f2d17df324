#pragma once
// One message encoded as a whole frame, for tests that compare or feed raw bytes.
#include <cstdint>
#include <vector>

#include "hardware/protocol/frame.h"
#include "hardware/protocol/messages.h"

namespace smc::test {

using Bytes = std::vector<std::uint8_t>;

template <typename M>
Bytes encode(const M& m) {
  Bytes out(protocol::kMaxFrameSize);
  out.resize(protocol::encode_message(m, out));
  return out;
}

}  // namespace smc::test
