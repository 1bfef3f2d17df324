// libFuzzer target of the protocol decoder (docs/protocol.md, "Fuzzing"). The first input byte picks
// a mode and a chunk size:
//   even: the rest is a raw byte stream, fed to a FrameDecoder in chunks (bit 1 set: with arrival
//         times, 7 ms a chunk, so partial frames expire on the way);
//   odd:  the rest is [type, payload...], framed with encode_frame and embedded between garbage
//         taken from the input, so the typed decoders see valid frames with arbitrary payloads.
// For every frame delivered, and at the end, it checks (trapping on failure, under ASan/UBSan):
//   - the payload is at most kMaxPayload and re-framing it gives a frame that decodes to itself;
//   - a payload that decodes into its typed message re-encodes to exactly the same bytes;
//   - bytes = frame bytes + bytes skipped + bytes buffered, and less than a frame stays buffered;
//   - in odd mode the embedded frame is delivered (it is preceded by garbage that cannot hide it).
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>

#include "hardware/protocol/frame.h"
#include "hardware/protocol/idl.h"
#include "hardware/protocol/sequence.h"

using namespace smc::protocol;

namespace {

void check(bool ok) {
  if (!ok) __builtin_trap();
}

template <typename M>
void check_typed(const Frame& f) {
  M m{};
  if (decode_message(f, m) != DecodeStatus::ok) return;
  std::array<std::uint8_t, kMaxFrameSize> out;
  const std::size_t n = encode_message(m, out);
  check(n == f.payload.size() + kFrameOverhead);
  check(std::memcmp(out.data() + kHeaderSize, f.payload.data(), f.payload.size()) == 0);
  check(out[2] == f.type);
}

void check_frame(const Frame& f) {
  check(f.payload.size() <= kMaxPayload);
  // Re-framed, it decodes to itself.
  std::array<std::uint8_t, kMaxFrameSize> out;
  const std::size_t n = encode_frame(f.type, f.payload, out);
  check(n == f.payload.size() + kFrameOverhead);
  FrameDecoder again;
  int frames = 0;
  again.feed(std::span(out).first(n), [&](const Frame& g) {
    ++frames;
    check(g.type == f.type && g.payload.size() == f.payload.size());
    check(std::memcmp(g.payload.data(), f.payload.data(), f.payload.size()) == 0);
  });
  check(frames == 1 && again.counters().bytes_skipped == 0);
  // The message list of the interface description (message_list.h): every type, none forgotten.
  visit_message(f.type, [&](auto tag) {
    using M = typename decltype(tag)::type;
    check_typed<M>(f);
    if constexpr (std::is_same_v<M, Telemetry>) {
      Telemetry t;
      if (decode_message(f, t) == DecodeStatus::ok) {
        SequenceTracker s;
        s.on_sequence(t.sequence - 1u);
        check(s.on_sequence(t.sequence) == 0 && s.lost() == 0);
      }
    }
  });
}

// Feeds `bytes` in chunks of `chunk`, checking every frame; returns the bytes in frames. With
// `timed`, each chunk arrives 7 ms after the last (the frame timeout is 50 ms), so partial frames
// expire on the way and the invariant must hold across the resyncs.
std::uint64_t run(FrameDecoder& d, std::span<const std::uint8_t> bytes, std::size_t chunk,
                  std::uint64_t& frames, bool timed = false) {
  std::uint64_t frame_bytes = 0;
  const auto on = [&](const Frame& f) {
    check_frame(f);
    frame_bytes += f.payload.size() + kFrameOverhead;
    ++frames;
  };
  std::uint64_t t_us = 0;
  for (std::size_t i = 0; i < bytes.size(); i += chunk) {
    const auto piece = bytes.subspan(i, std::min(chunk, bytes.size() - i));
    if (timed)
      d.feed(piece, t_us += 7000, on);
    else
      d.feed(piece, on);
  }
  if (timed) d.expire(t_us + 1000000, on);
  return frame_bytes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t mode = data[0];
  const std::size_t chunk = 1 + (mode >> 1) * 9u;  // 1 .. 1144 bytes
  const std::span<const std::uint8_t> rest(data + 1, size - 1);
  FrameDecoder d(50000);
  std::uint64_t frames = 0;
  std::uint64_t frame_bytes = 0;
  if ((mode & 1) == 0) {
    frame_bytes = run(d, rest, chunk, frames, (mode & 2) != 0);
  } else {
    if (rest.empty()) return 0;
    // [type][payload]: frame the payload (up to the maximum) and put the input's tail, with its start
    // bytes removed so it cannot begin a candidate, in front of it as garbage.
    const std::size_t len = std::min(rest.size() - 1, kMaxPayload);
    std::array<std::uint8_t, kMaxFrameSize> frame;
    const std::size_t n = encode_frame(rest[0], rest.subspan(1, len), frame);
    check(n == len + kFrameOverhead);
    std::array<std::uint8_t, 64> garbage{};
    const std::span<const std::uint8_t> tail = rest.subspan(1 + len);
    std::size_t g = 0;
    for (const std::uint8_t b : tail.first(std::min<std::size_t>(tail.size(), garbage.size())))
      garbage[g++] = b == kSync0 ? 0 : b;
    frame_bytes = run(d, std::span(garbage).first(g), chunk, frames);
    frame_bytes += run(d, std::span(frame).first(n), chunk, frames);
    check(frames == 1);
  }
  const DecoderCounters& c = d.counters();
  check(c.frames == frames);
  check(c.bytes == frame_bytes + c.bytes_skipped + d.buffered());
  check(d.buffered() < kMaxFrameSize);
  return 0;
}
