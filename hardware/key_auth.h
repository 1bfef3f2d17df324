#pragma once
// The desktop's AuthCrypto (protocol/auth.h): a pre-shared key read from a file, HMAC-SHA-256,
// nonces and constant-time comparison from libsodium (crypto_auth_hmacsha256, randombytes_buf,
// sodium_memcmp). Used by smc-target and the host link (TargetLink, smc-link).
//
// Key file: hex text, 64 to 128 hex digits (32 to 64 bytes of key), optional whitespace and newline
// around it, e.g. made by `openssl rand -hex 32 > link.key; chmod 600 link.key`. Refused when it is
// not a regular file, or any group or other permission bit is set (like ssh's private keys), or its
// content is not that. The key is never printed, logged or part of an error message.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "hardware/protocol/auth.h"

namespace smc::hardware {

inline constexpr std::size_t kKeyMinBytes = 32;
inline constexpr std::size_t kKeyMaxBytes = 64;

class KeyAuth final : public protocol::AuthCrypto {
 public:
  KeyAuth() = default;  ///< no key: has_key() is false
  ~KeyAuth();
  KeyAuth(const KeyAuth&) = delete;
  KeyAuth& operator=(const KeyAuth&) = delete;

  /// Reads the key file at `path`; false with `error` (naming the file and the rule, never key bytes).
  bool load(const std::string& path, std::string& error);
  /// Tests: a key given as bytes (kKeyMinBytes .. kKeyMaxBytes).
  bool set_key(const std::uint8_t* key, std::size_t size);

  bool has_key() const noexcept override { return size_ > 0; }
  void random(std::span<std::uint8_t> out) noexcept override;
  void mac(std::span<const std::uint8_t> message, protocol::Mac& out) const noexcept override;
  bool equal(const protocol::Mac& a, const protocol::Mac& b) const noexcept override;

 private:
  std::array<std::uint8_t, kKeyMaxBytes> key_{};
  std::size_t size_ = 0;
};

/// Whether a listening address is loopback only (127.0.0.0/8, ::1, "localhost"): numeric text as
/// given to --bind. Anything else (0.0.0.0, ::, a LAN address, a name) is not.
bool is_loopback_address(const std::string& address);

}  // namespace smc::hardware
