#pragma once
// The parameter-schema hash exchanged in HELLO (docs/protocol.md, "Schema hash"): a 32-bit FNV-1a
// over everything that gives a parameter id or an enumeration value its meaning, so a host and a
// target built from different tables refuse to run instead of misreading each other's values.
//
// Hashed, in order: for each parameter table (gains 0, drive 1, reference 2) the section byte, the
// row count (u16 LE) and for each row: key, NUL, unit, NUL, min, max, default (the binary64 bit
// patterns, LE), flags (bit 0 min_inclusive, bit 1 max_inclusive, bit 2 integer); then the controller
// kinds (section 0x80) and the reference kinds (section 0x81): count (u16 LE), each name and a NUL.
// Symbols and help texts are not hashed: rewording them changes no value's meaning.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "control/param_spec.h"

namespace smc::protocol {

inline constexpr std::uint32_t kFnv1aOffset = 2166136261u;
inline constexpr std::uint32_t kFnv1aPrime = 16777619u;

/// FNV-1a (32-bit) continued from `hash` over `bytes`.
constexpr std::uint32_t fnv1a32(std::span<const std::uint8_t> bytes,
                                std::uint32_t hash = kFnv1aOffset) noexcept {
  for (const std::uint8_t b : bytes) hash = (hash ^ b) * kFnv1aPrime;
  return hash;
}
constexpr std::uint32_t fnv1a32(std::string_view text, std::uint32_t hash = kFnv1aOffset) noexcept {
  for (const char c : text) hash = (hash ^ static_cast<std::uint8_t>(c)) * kFnv1aPrime;
  return hash;
}

inline constexpr std::uint8_t kSchemaControllerKinds = 0x80;
inline constexpr std::uint8_t kSchemaReferenceKinds = 0x81;

/// Builds a schema hash section by section (schema_hash() uses it on the built-in tables; tests use
/// it on modified copies).
class SchemaHasher {
 public:
  /// Starts a parameter table section: the section byte and the row count.
  void table(std::uint8_t section, std::size_t rows) noexcept;
  void row(const control::ParamSpec& spec) noexcept;
  /// Starts a list of names (an enumeration in value order).
  void names(std::uint8_t section, std::size_t count) noexcept;
  void name(std::string_view name) noexcept;
  std::uint32_t value() const noexcept { return hash_; }

 private:
  void byte(std::uint8_t b) noexcept { hash_ = (hash_ ^ b) * kFnv1aPrime; }
  void u16(std::size_t v) noexcept;
  void f64(double v) noexcept;
  void text(const char* s) noexcept;

  std::uint32_t hash_ = kFnv1aOffset;
};

/// The schema hash of control/'s tables as built into this binary.
std::uint32_t schema_hash() noexcept;

}  // namespace smc::protocol
