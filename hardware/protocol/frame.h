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
// good frame hidden inside a bad candidate is still found. Fixed buffer of 2 * kMaxFrameSize bytes.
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
};

class FrameDecoder {
 public:
  static constexpr std::size_t kBufferSize = 2 * kMaxFrameSize;

  /// Appends as many of `bytes` as fit and returns how many were taken. Never 0 for a non-empty
  /// input once poll() has returned nullopt.
  std::size_t write(std::span<const std::uint8_t> bytes) noexcept;

  /// The next valid frame in the buffered bytes, or nullopt when more bytes are needed.
  std::optional<Frame> poll() noexcept;

  /// write + poll until `bytes` is used up, calling on_frame(const Frame&) for each valid frame.
  template <typename OnFrame>
  void feed(std::span<const std::uint8_t> bytes, OnFrame&& on_frame) {
    while (!bytes.empty()) {
      bytes = bytes.subspan(write(bytes));
      while (const auto frame = poll()) on_frame(*frame);
    }
  }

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
  DecoderCounters counters_;
};

}  // namespace smc::protocol
