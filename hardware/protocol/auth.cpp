#include "hardware/protocol/auth.h"

#include <algorithm>

namespace smc::protocol {

namespace {

template <std::size_t N>
void write_bytes(Writer& w, const std::array<std::uint8_t, N>& b) noexcept {
  for (const std::uint8_t x : b) w.u8(x);
}

template <std::size_t N>
void read_bytes(Reader& r, std::array<std::uint8_t, N>& b) noexcept {
  for (std::uint8_t& x : b) x = r.u8();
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

void write_payload(Writer& w, const AuthChallenge& m) noexcept {
  if ((m.flags & ~kAuthFlagsMask) != 0) w.fail();
  w.u8(m.flags);
  write_bytes(w, m.nonce);
}
void read_payload(Reader& r, AuthChallenge& m) noexcept {
  m.flags = r.u8();
  if ((m.flags & ~kAuthFlagsMask) != 0) r.fail();
  read_bytes(r, m.nonce);
}

void write_payload(Writer& w, const AuthResponse& m) noexcept {
  write_bytes(w, m.host_nonce);
  write_bytes(w, m.mac);
}
void read_payload(Reader& r, AuthResponse& m) noexcept {
  read_bytes(r, m.host_nonce);
  read_bytes(r, m.mac);
}

void write_payload(Writer& w, const AuthResult& m) noexcept {
  const auto v = static_cast<std::uint8_t>(m.verdict);
  if (v >= kAuthVerdictCount) w.fail();
  w.u8(v);
  write_bytes(w, m.mac);
}
void read_payload(Reader& r, AuthResult& m) noexcept {
  const std::uint8_t v = r.u8();
  if (v >= kAuthVerdictCount) r.fail();
  m.verdict = v < kAuthVerdictCount ? static_cast<AuthVerdict>(v) : AuthVerdict::refused;
  read_bytes(r, m.mac);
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
