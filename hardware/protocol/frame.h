#pragma once
// Framing of the link protocol (docs/protocol.md, "Frame"): how messages survive a byte stream.
//
//   offset  0     1     2     3      4      5       6 .. 5+N   6+N .. 9+N
//           0xA5  0x5A  type  len_lo len_hi hcheck  payload    CRC-32C (LE)
//   hcheck = CRC-8/I-432-1 of bytes 2..4; CRC-32C of bytes 2..5+N; N <= kMaxPayload = 1024.
//
// Encoder: encode_frame() / finish_frame() write a complete frame into a caller's buffer.
// Decoder: FrameDecoder takes bytes in any chunking (write + poll, or feed with a callback) and
// returns each valid frame once. A header whose check byte fails or whose length exceeds the maximum
// is rejected as soon as its 6 bytes are in, so a corrupted length never makes the receiver wait; a
// frame whose CRC fails is dropped and the search restarts one byte after its start marker, so a
// good frame hidden inside a bad candidate is still found. A frame whose header was accepted but
// which is not complete frame_timeout_us after that (a truncated frame: its claimed length never
// arrives) is discarded by expire(now_us) and the search restarts one byte after its marker, so
// the traffic behind it is not held back. The decoder reads no clock: the caller passes the time.
// Fixed buffer of 2 * kMaxFrameSize bytes.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace smc::protocol {

inline constexpr std::uint8_t kSync0 = 0xA5;
inline constexpr std::uint8_t kSync1 = 0x5A;
inline constexpr std::size_t kHeaderSize = 6;  ///< sync0, sync1, type, length (u16 LE), hcheck
inline constexpr std::size_t kCrcSize = 4;
inline constexpr std::size_t kFrameOverhead = kHeaderSize + kCrcSize;
inline constexpr std::size_t kMaxPayload = 1024;
inline constexpr std::size_t kMaxFrameSize = kMaxPayload + kFrameOverhead;  ///< 1034 bytes

/// A decoded frame. `payload` points into the decoder's buffer: valid until its next call.
struct Frame {
  std::uint8_t type;
  std::span<const std::uint8_t> payload;
};

/// Writes the frame of `type` and `payload` into `out`; returns its size (payload + 10), or 0 if the
/// payload exceeds kMaxPayload or `out` is too small. `payload` must not overlap `out`.
std::size_t encode_frame(std::uint8_t type, std::span<const std::uint8_t> payload,
                         std::span<std::uint8_t> out) noexcept;

/// Completes a frame whose payload of `payload_size` bytes is already at out[kHeaderSize...]: writes
/// the header and the CRC. Returns the frame size, or 0 under the same conditions as encode_frame.
std::size_t finish_frame(std::uint8_t type, std::size_t payload_size, std::span<std::uint8_t> out) noexcept;

struct DecoderCounters {
  std::uint64_t bytes = 0;          ///< bytes given to write()
  std::uint64_t frames = 0;         ///< valid frames returned
  std::uint64_t crc_errors = 0;     ///< complete candidates whose CRC-32C did not match
  std::uint64_t length_errors = 0;  ///< headers rejected: check byte wrong or length > kMaxPayload
  std::uint64_t resyncs = 0;        ///< times sync was lost (each run of skipped bytes counts once)
  std::uint64_t bytes_skipped = 0;  ///< bytes discarded outside valid frames
  std::uint64_t timeouts = 0;       ///< partial frames discarded by expire() (frame timeout)
};

class FrameDecoder {
 public:
  static constexpr std::size_t kBufferSize = 2 * kMaxFrameSize;
  /// Default frame timeout: a 1034-byte frame takes 90 ms at 115,200 baud (the slowest link the
  /// protocol is sized for), plus scheduling slack of a loaded desktop (docs/protocol.md).
  static constexpr std::uint64_t kDefaultFrameTimeoutUs = 250000;

  explicit FrameDecoder(std::uint64_t frame_timeout_us = kDefaultFrameTimeoutUs) noexcept
      : frame_timeout_us_(frame_timeout_us) {}

  /// Appends as many of `bytes` as fit and returns how many were taken. Never 0 for a non-empty
  /// input once poll() has returned nullopt.
  std::size_t write(std::span<const std::uint8_t> bytes) noexcept;

  /// The next valid frame in the buffered bytes, or nullopt when more bytes are needed.
  std::optional<Frame> poll() noexcept;

  /// write + poll until `bytes` is used up, calling on_frame(const Frame&) for each valid frame.
  /// The time is that of the last call that gave one (a decoder never given a time never expires).
  template <typename OnFrame>
  void feed(std::span<const std::uint8_t> bytes, OnFrame&& on_frame) {
    while (!bytes.empty()) {
      bytes = bytes.subspan(write(bytes));
      while (const auto frame = poll()) on_frame(*frame);
    }
  }
  /// The same, the bytes arriving at `now_us` (a monotonic time): the bytes are decoded first (so a
  /// frame they complete is delivered, however late), then a partial frame still incomplete and
  /// older than the timeout is expired (expire). Only bytes arriving can be held back behind a
  /// truncated frame, so expiring on arrival suffices; a quiet link needs no timer.
  template <typename OnFrame>
  void feed(std::span<const std::uint8_t> bytes, std::uint64_t now_us, OnFrame&& on_frame) {
    now_us_ = now_us;
    feed(bytes, on_frame);
    expire(now_us, on_frame);
  }
  /// Discards a partial frame whose header was accepted more than frame_timeout_us before `now_us`
  /// (counted in `timeouts`, its bytes in bytes_skipped), resyncs one byte after its marker and
  /// delivers the frames found in the bytes it held. Returns true if it discarded one.
  template <typename OnFrame>
  bool expire(std::uint64_t now_us, OnFrame&& on_frame) {
    now_us_ = now_us;
    if (pending_ == 0 || frame_timeout_us_ == 0 || now_us < pending_since_us_ ||
        now_us - pending_since_us_ <= frame_timeout_us_)
      return false;
    ++counters_.timeouts;
    skip(1);
    while (const auto frame = poll()) on_frame(*frame);
    return true;
  }
  std::uint64_t frame_timeout_us() const noexcept { return frame_timeout_us_; }
  /// 0: never expire a partial frame.
  void set_frame_timeout_us(std::uint64_t us) noexcept { frame_timeout_us_ = us; }

  const DecoderCounters& counters() const noexcept { return counters_; }
  /// Bytes held that are not yet a frame or discarded (bytes = frame bytes + skipped + buffered).
  std::size_t buffered() const noexcept { return end_ - start_; }
  /// Drops the buffered bytes (e.g. after a reconnect); the counters are kept.
  void reset() noexcept;
  void reset_counters() noexcept { counters_ = {}; }

 private:
  void skip(std::size_t n) noexcept;

  std::array<std::uint8_t, kBufferSize> buf_{};
  std::size_t start_ = 0;    ///< first unparsed byte
  std::size_t end_ = 0;      ///< one past the last buffered byte
  std::size_t pending_ = 0;  ///< total size of the frame whose header at start_ was accepted, 0: none
  bool skipping_ = false;    ///< inside a run of skipped bytes (for counting resyncs)
  std::uint64_t frame_timeout_us_;
  std::uint64_t now_us_ = 0;            ///< the last time given (feed with a time, expire)
  std::uint64_t pending_since_us_ = 0;  ///< when the header at start_ was accepted
  DecoderCounters counters_;
};

}  // namespace smc::protocol
