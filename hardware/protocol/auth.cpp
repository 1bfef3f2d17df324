#include "hardware/protocol/auth.h"

#include <algorithm>

namespace smc::protocol {

namespace {

template <std::size_t N>
void write_bytes(Writer& w, const std::array<std::uint8_t, N>& b) noexcept {
  for (const std::uint8_t x : b) w.u8(x);
}

constexpr char kHostLabel[kAuthLabelBytes + 1] = "smc-auth v3 host";
constexpr char kTargetLabel[kAuthLabelBytes + 1] = "smc-auth v3 trgt";

// u8 n, then the n payload bytes of `h`.
void write_hello_field(Writer& w, const Hello& h) noexcept {
  std::array<std::uint8_t, kHelloPayloadMax> buf{};
  Writer inner(buf);
  write_payload(inner, h);
  if (!inner.ok()) {
    w.fail();
    return;
  }
  w.u8(static_cast<std::uint8_t>(inner.size()));
  for (std::size_t i = 0; i < inner.size(); ++i) w.u8(buf[i]);
}

}  // namespace

const char* describe(AuthVerdict verdict) noexcept {
  switch (verdict) {
    case AuthVerdict::ok:
      return "authenticated";
    case AuthVerdict::refused:
      return "refused (wrong key or replayed response)";
    case AuthVerdict::no_challenge:
      return "no unused challenge";
    case AuthVerdict::no_key:
      return "the target has no key";
  }
  return "?";
}

std::size_t auth_transcript(AuthProver prover, const Nonce& target_nonce, const Nonce& host_nonce,
                            const Hello& host_hello, const Hello& target_hello,
                            std::span<std::uint8_t> out) noexcept {
  Writer w(out);
  const char* label = prover == AuthProver::host ? kHostLabel : kTargetLabel;
  for (std::size_t i = 0; i < kAuthLabelBytes; ++i) w.u8(static_cast<std::uint8_t>(label[i]));
  write_bytes(w, target_nonce);
  write_bytes(w, host_nonce);
  write_hello_field(w, host_hello);
  write_hello_field(w, target_hello);
  return w.ok() ? w.size() : 0;
}

bool auth_mac(const AuthCrypto& crypto, AuthProver prover, const Nonce& target_nonce, const Nonce& host_nonce,
              const Hello& host_hello, const Hello& target_hello, Mac& mac) noexcept {
  std::array<std::uint8_t, kAuthTranscriptMax> buf{};
  const std::size_t n = auth_transcript(prover, target_nonce, host_nonce, host_hello, target_hello, buf);
  if (n == 0) {
    mac.fill(0);
    return false;
  }
  crypto.mac(std::span<const std::uint8_t>(buf.data(), n), mac);
  return true;
}

}  // namespace smc::protocol
