#pragma once
// Explicit little-endian serialisation for the protocol's payloads: a Writer and a Reader over a
// caller's byte span, bounds-checked, never allocating, never throwing. A failed operation (no room,
// not enough bytes, string too long) sets a sticky error; check ok() once at the end.
//
// Scalars: unsigned integers LSB first; float/double as the little-endian bytes of their IEEE-754
// binary32/binary64 bit pattern (std::bit_cast, so NaN payloads and infinities pass unchanged).
// Strings: a u8 byte count, then that many bytes, no NUL on the wire (FixedString<N>, N <= 255).
#include <array>
#include <bit>
#include <climits>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string_view>

namespace smc::protocol {

static_assert(CHAR_BIT == 8, "the wire format is defined in octets");
static_assert(std::numeric_limits<float>::is_iec559 && sizeof(float) == 4, "float must be IEEE-754 binary32");
static_assert(std::numeric_limits<double>::is_iec559 && sizeof(double) == 8,
              "double must be IEEE-754 binary64");

/// A string of at most N bytes stored in place (NUL-terminated, zero-filled after the text so that
/// == compares the text). No NUL inside the text.
template <std::size_t N>
struct FixedString {
  static_assert(N <= 255, "the wire length prefix is one byte");
  static constexpr std::size_t kMaxSize = N;
  std::array<char, N + 1> chars{};
  std::uint8_t size = 0;

  /// Copies `text`; false (and *this unchanged) if it is longer than N or contains a NUL.
  constexpr bool assign(std::string_view text) noexcept {
    if (text.size() > N || text.find('\0') != std::string_view::npos) return false;
    chars = {};
    for (std::size_t i = 0; i < text.size(); ++i) chars[i] = text[i];
    size = static_cast<std::uint8_t>(text.size());
    return true;
  }
  constexpr std::string_view view() const noexcept { return {chars.data(), size}; }
  constexpr const char* c_str() const noexcept { return chars.data(); }
  friend constexpr bool operator==(const FixedString&, const FixedString&) = default;
};

class Writer {
 public:
  explicit constexpr Writer(std::span<std::uint8_t> out) noexcept : out_(out) {}

  constexpr void u8(std::uint8_t v) noexcept {
    if (!room(1)) return;
    out_[pos_++] = v;
  }
  constexpr void u16(std::uint16_t v) noexcept { le(v, 2); }
  constexpr void u32(std::uint32_t v) noexcept { le(v, 4); }
  constexpr void u64(std::uint64_t v) noexcept { le(v, 8); }
  constexpr void f32(float v) noexcept { le(std::bit_cast<std::uint32_t>(v), 4); }
  constexpr void f64(double v) noexcept { le(std::bit_cast<std::uint64_t>(v), 8); }
  template <std::size_t N>
  constexpr void str(const FixedString<N>& s) noexcept {
    if (s.size > N) {
      ok_ = false;
      return;
    }
    u8(s.size);
    if (!room(s.size)) return;
    for (std::size_t i = 0; i < s.size; ++i) out_[pos_++] = static_cast<std::uint8_t>(s.chars[i]);
  }

  /// Marks the output invalid (the message held a value the protocol does not allow).
  constexpr void fail() noexcept { ok_ = false; }

  constexpr bool ok() const noexcept { return ok_; }
  constexpr std::size_t size() const noexcept { return pos_; }

 private:
  constexpr bool room(std::size_t n) noexcept {
    if (!ok_ || out_.size() - pos_ < n) ok_ = false;
    return ok_;
  }
  constexpr void le(std::uint64_t v, std::size_t bytes) noexcept {
    if (!room(bytes)) return;
    for (std::size_t i = 0; i < bytes; ++i) out_[pos_++] = static_cast<std::uint8_t>(v >> (8 * i));
  }

  std::span<std::uint8_t> out_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

class Reader {
 public:
  explicit constexpr Reader(std::span<const std::uint8_t> in) noexcept : in_(in) {}

  constexpr std::uint8_t u8() noexcept { return static_cast<std::uint8_t>(le(1)); }
  constexpr std::uint16_t u16() noexcept { return static_cast<std::uint16_t>(le(2)); }
  constexpr std::uint32_t u32() noexcept { return static_cast<std::uint32_t>(le(4)); }
  constexpr std::uint64_t u64() noexcept { return le(8); }
  constexpr float f32() noexcept { return std::bit_cast<float>(u32()); }
  constexpr double f64() noexcept { return std::bit_cast<double>(u64()); }
  /// Reads a length-prefixed string; fails if longer than N or containing a NUL.
  template <std::size_t N>
  constexpr void str(FixedString<N>& s) noexcept {
    const std::uint8_t n = u8();
    if (!ok_ || n > N || !have(n)) {
      ok_ = false;
      return;
    }
    s.chars = {};
    for (std::size_t i = 0; i < n; ++i) {
      const auto c = static_cast<char>(in_[pos_++]);
      if (c == '\0') ok_ = false;
      s.chars[i] = c;
    }
    s.size = n;
  }
  /// Marks the payload invalid (a field held a value outside its range).
  constexpr void fail() noexcept { ok_ = false; }

  constexpr bool ok() const noexcept { return ok_; }
  constexpr std::size_t remaining() const noexcept { return in_.size() - pos_; }

 private:
  constexpr bool have(std::size_t n) noexcept {
    if (!ok_ || in_.size() - pos_ < n) ok_ = false;
    return ok_;
  }
  constexpr std::uint64_t le(std::size_t bytes) noexcept {
    if (!have(bytes)) return 0;
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < bytes; ++i) v |= std::uint64_t{in_[pos_++]} << (8 * i);
    return v;
  }

  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace smc::protocol
