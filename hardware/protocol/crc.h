#pragma once
// The two checksums of the link protocol (docs/protocol.md, "Checksums"), table-driven, no heap.
//
//   CRC-8/I-432-1 (the ATM header error control): poly 0x07, init 0x00, refin = refout = false,
//     xorout 0x55; check("123456789") = 0xA1. Guards the frame header (type and length).
//   CRC-32C (Castagnoli, iSCSI): poly 0x1EDC6F41 (reflected 0x82F63B78), init 0xFFFFFFFF,
//     refin = refout = true, xorout 0xFFFFFFFF; check("123456789") = 0xE3069283. Guards the frame.
//
// Incremental use: s = crc32c_begin(); s = crc32c_update(s, part)...; crc = crc32c_end(s).
#include <cstdint>
#include <span>

namespace smc::protocol {

/// CRC-8/I-432-1 of `data`.
std::uint8_t crc8_header(std::span<const std::uint8_t> data) noexcept;

constexpr std::uint32_t crc32c_begin() noexcept {
  return 0xFFFFFFFFu;
}
/// Feeds `data` into a running CRC-32C register (as returned by crc32c_begin or a previous update).
std::uint32_t crc32c_update(std::uint32_t state, std::span<const std::uint8_t> data) noexcept;
constexpr std::uint32_t crc32c_end(std::uint32_t state) noexcept {
  return state ^ 0xFFFFFFFFu;
}
/// CRC-32C of `data` in one call.
std::uint32_t crc32c(std::span<const std::uint8_t> data) noexcept;

}  // namespace smc::protocol
