#include "hardware/protocol/crc.h"

#include <array>

namespace smc::protocol {

namespace {

// Both tables are computed at compile time (256 bytes + 1 KiB of read-only data on a target).
constexpr std::array<std::uint8_t, 256> make_crc8_table() {
  std::array<std::uint8_t, 256> t{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned c = i;
    for (int k = 0; k < 8; ++k) c = (c & 0x80u) != 0 ? ((c << 1) ^ 0x07u) & 0xFFu : (c << 1) & 0xFFu;
    t[i] = static_cast<std::uint8_t>(c);
  }
  return t;
}

constexpr std::array<std::uint32_t, 256> make_crc32c_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) != 0 ? (c >> 1) ^ 0x82F63B78u : c >> 1;
    t[i] = c;
  }
  return t;
}

constexpr auto kCrc8Table = make_crc8_table();
constexpr auto kCrc32cTable = make_crc32c_table();

}  // namespace

std::uint8_t crc8_header(std::span<const std::uint8_t> data) noexcept {
  std::uint8_t c = 0x00;
  for (const std::uint8_t b : data) c = kCrc8Table[static_cast<std::uint8_t>(c ^ b)];
  return static_cast<std::uint8_t>(c ^ 0x55u);
}

std::uint32_t crc32c_update(std::uint32_t state, std::span<const std::uint8_t> data) noexcept {
  for (const std::uint8_t b : data) state = (state >> 8) ^ kCrc32cTable[(state ^ b) & 0xFFu];
  return state;
}

std::uint32_t crc32c(std::span<const std::uint8_t> data) noexcept {
  return crc32c_end(crc32c_update(crc32c_begin(), data));
}

}  // namespace smc::protocol
