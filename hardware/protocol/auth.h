#pragma once
// Authentication of a link session (docs/protocol.md, "Authentication" and "Threat model"): a
// mutual HMAC-SHA-256 challenge-response after the HELLO exchange, with a pre-shared key.
//
//   T->H AUTH_CHALLENGE {flags, nonce_T}      after every matching HELLO (a fresh nonce_T each time)
//   H->T AUTH_RESPONSE  {nonce_H, mac_H}      mac_H = HMAC(key, transcript(host, ...))
//   T->H AUTH_RESULT    {verdict, mac_T}      mac_T = HMAC(key, transcript(target, ...)) when ok
// transcript(prover) = label(prover) || nonce_T || nonce_H || u8 n || host HELLO payload (n bytes) ||
//                      u8 m || target HELLO payload (m bytes); the labels are 16 ASCII bytes.
// A challenge answers one AUTH_RESPONSE only (right or wrong): a replayed response meets a new nonce_T.
//
// This library holds no key, reads no randomness and computes no MAC: AuthCrypto is provided by the
// program (libsodium on the desktop, hardware/key_auth.h). No heap, no exceptions.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hardware/protocol/messages.h"

namespace smc::protocol {

inline constexpr std::size_t kNonceBytes = 32;
inline constexpr std::size_t kMacBytes = 32;
using Nonce = std::array<std::uint8_t, kNonceBytes>;
using Mac = std::array<std::uint8_t, kMacBytes>;

enum AuthFlags : std::uint8_t {
  kAuthKey = 1u << 0,       ///< the target has a key: it expects AUTH_RESPONSE, nonce_T is valid
  kAuthRequired = 1u << 1,  ///< control commands need an authenticated session
};
inline constexpr std::uint8_t kAuthFlagsMask = 0x03;

struct AuthChallenge {
  static constexpr MsgType kType = MsgType::auth_challenge;
  std::uint8_t flags = 0;  ///< AuthFlags
  Nonce nonce{};           ///< nonce_T (all zero without kAuthKey)
  friend bool operator==(const AuthChallenge&, const AuthChallenge&) = default;
};

struct AuthResponse {
  static constexpr MsgType kType = MsgType::auth_response;
  Nonce host_nonce{};  ///< nonce_H, fresh from the host's OS random source
  Mac mac{};           ///< mac_H
  friend bool operator==(const AuthResponse&, const AuthResponse&) = default;
};

enum class AuthVerdict : std::uint8_t {
  ok = 0,            ///< mac_H verified: the session is authenticated; mac_T proves the target
  refused = 1,       ///< mac_H wrong (another key, or a replay against a new nonce_T)
  no_challenge = 2,  ///< no unused challenge (none sent, or already answered): send HELLO again
  no_key = 3,        ///< this target has no key
};
inline constexpr std::uint8_t kAuthVerdictCount = 4;
const char* describe(AuthVerdict verdict) noexcept;

struct AuthResult {
  static constexpr MsgType kType = MsgType::auth_result;
  AuthVerdict verdict = AuthVerdict::ok;
  Mac mac{};  ///< mac_T when ok, else all zero
  friend bool operator==(const AuthResult&, const AuthResult&) = default;
};

// Their codecs are declared with every message's (messages.h) and defined in messages.cpp.

/// The key, the randomness and the MAC, provided by the program. The key never leaves it.
class AuthCrypto {
 public:
  virtual bool has_key() const noexcept = 0;
  /// Fills `out` from the OS random source.
  virtual void random(std::span<std::uint8_t> out) noexcept = 0;
  /// HMAC-SHA-256 of `message` with the key.
  virtual void mac(std::span<const std::uint8_t> message, Mac& out) const noexcept = 0;
  /// a == b in constant time.
  virtual bool equal(const Mac& a, const Mac& b) const noexcept = 0;

 protected:
  ~AuthCrypto() = default;
};

enum class AuthProver : std::uint8_t { host, target };
inline constexpr std::size_t kAuthLabelBytes = 16;
inline constexpr std::size_t kHelloPayloadMax = 14 + kFirmwareIdMax;
inline constexpr std::size_t kAuthTranscriptMax =
    kAuthLabelBytes + 2 * kNonceBytes + 2 * (1 + kHelloPayloadMax);

/// The transcript `prover` MACs (see the top of this file) into `out`; its size, 0 if it does not fit
/// or a HELLO does not encode.
std::size_t auth_transcript(AuthProver prover, const Nonce& target_nonce, const Nonce& host_nonce,
                            const Hello& host_hello, const Hello& target_hello,
                            std::span<std::uint8_t> out) noexcept;

/// mac = HMAC(key, auth_transcript(...)); false if the transcript could not be built (mac zeroed).
bool auth_mac(const AuthCrypto& crypto, AuthProver prover, const Nonce& target_nonce, const Nonce& host_nonce,
              const Hello& host_hello, const Hello& target_hello, Mac& mac) noexcept;

}  // namespace smc::protocol
