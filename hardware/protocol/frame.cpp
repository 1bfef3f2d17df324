#include "hardware/protocol/frame.h"

#include <algorithm>
#include <cstring>

#include "hardware/protocol/crc.h"

namespace smc::protocol {

namespace {

std::uint32_t read_le32(const std::uint8_t* p) noexcept {
  return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 |
         std::uint32_t{p[3]} << 24;
}

}  // namespace

std::size_t finish_frame(std::uint8_t type, std::size_t payload_size, std::span<std::uint8_t> out) noexcept {
  if (payload_size > kMaxPayload || out.size() < payload_size + kFrameOverhead) return 0;
  out[0] = kSync0;
  out[1] = kSync1;
  out[2] = type;
  out[3] = static_cast<std::uint8_t>(payload_size & 0xFFu);
  out[4] = static_cast<std::uint8_t>(payload_size >> 8);
  out[5] = crc8_header(out.subspan(2, 3));
  const std::uint32_t crc = crc32c(out.subspan(2, kHeaderSize - 2 + payload_size));
  std::uint8_t* c = out.data() + kHeaderSize + payload_size;
  for (int i = 0; i < 4; ++i) c[i] = static_cast<std::uint8_t>(crc >> (8 * i));
  return payload_size + kFrameOverhead;
}

std::size_t encode_frame(std::uint8_t type, std::span<const std::uint8_t> payload,
                         std::span<std::uint8_t> out) noexcept {
  if (payload.size() > kMaxPayload || out.size() < payload.size() + kFrameOverhead) return 0;
  std::copy(payload.begin(), payload.end(), out.begin() + kHeaderSize);
  return finish_frame(type, payload.size(), out);
}

std::size_t FrameDecoder::write(std::span<const std::uint8_t> bytes) noexcept {
  // Compact only when the tail is full: what is left then is less than one frame, so each move of at
  // most kMaxFrameSize bytes is followed by more than kMaxFrameSize appends (amortised O(1) a byte).
  if (end_ == kBufferSize && start_ > 0) {
    std::memmove(buf_.data(), buf_.data() + start_, end_ - start_);
    end_ -= start_;
    start_ = 0;
  }
  const std::size_t n = std::min(bytes.size(), kBufferSize - end_);
  std::copy_n(bytes.begin(), n, buf_.begin() + static_cast<std::ptrdiff_t>(end_));
  end_ += n;
  counters_.bytes += n;
  return n;
}

void FrameDecoder::skip(std::size_t n) noexcept {
  start_ += n;
  pending_ = 0;
  counters_.bytes_skipped += n;
  if (!skipping_) ++counters_.resyncs;
  skipping_ = true;
}

std::optional<Frame> FrameDecoder::poll() noexcept {
  for (;;) {
    const std::size_t avail = end_ - start_;
    if (avail == 0) {
      start_ = end_ = 0;
      return std::nullopt;
    }
    const std::uint8_t* p = buf_.data() + start_;
    if (p[0] != kSync0) {
      // Garbage: skip straight to the next possible start marker.
      const void* next = std::memchr(p, kSync0, avail);
      skip(next == nullptr ? avail : static_cast<std::size_t>(static_cast<const std::uint8_t*>(next) - p));
      continue;
    }
    if (avail < 2) return std::nullopt;
    if (p[1] != kSync1) {
      skip(1);
      continue;
    }
    if (pending_ == 0) {
      if (avail < kHeaderSize) return std::nullopt;
      const std::size_t length = std::size_t{p[3]} | std::size_t{p[4]} << 8;
      if (crc8_header({p + 2, 3}) != p[5] || length > kMaxPayload) {
        ++counters_.length_errors;
        skip(1);
        continue;
      }
      pending_ = length + kFrameOverhead;
      pending_since_us_ = now_us_;
    }
    if (avail < pending_) return std::nullopt;
    const std::size_t total = pending_;
    if (crc32c({p + 2, total - kCrcSize - 2}) != read_le32(p + total - kCrcSize)) {
      ++counters_.crc_errors;
      skip(1);  // restart one byte after the start marker: a real frame may begin inside this one
      continue;
    }
    start_ += total;
    pending_ = 0;
    skipping_ = false;
    ++counters_.frames;
    return Frame{p[2], {p + kHeaderSize, total - kFrameOverhead}};
  }
}

void FrameDecoder::reset() noexcept {
  start_ = end_ = pending_ = 0;
  pending_since_us_ = 0;
  skipping_ = false;
}

}  // namespace smc::protocol
