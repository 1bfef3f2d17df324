#include "hardware/key_auth.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace smc::hardware {

namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool is_space(char c) {
  return c == ' ' || c == '\n' || c == '\r' || c == '\t';
}

bool sodium_ready() {
  static const bool ok = sodium_init() >= 0;  // idempotent and thread-safe; once is enough
  return ok;
}

}  // namespace

KeyAuth::~KeyAuth() {
  sodium_memzero(key_.data(), key_.size());
}

bool KeyAuth::set_key(const std::uint8_t* key, std::size_t size) {
  if (!sodium_ready() || key == nullptr || size < kKeyMinBytes || size > kKeyMaxBytes) return false;
  std::memcpy(key_.data(), key, size);
  size_ = size;
  return true;
}

bool KeyAuth::load(const std::string& path, std::string& error) {
  sodium_memzero(key_.data(), key_.size());
  size_ = 0;
  if (!sodium_ready()) {
    error = "libsodium failed to initialise";
    return false;
  }
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) {
    error = "--key-file " + path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    error = "--key-file " + path + ": not a regular file";
    return false;
  }
  if ((st.st_mode & 077) != 0) {
    ::close(fd);
    error = "--key-file " + path + ": readable or writable by group or others (chmod 600 it)";
    return false;
  }
  // 128 hex digits with some whitespace at most: read a little more to detect a longer file.
  std::array<char, 2 * kKeyMaxBytes + 64> text{};
  std::size_t n = 0;
  for (;;) {
    const ssize_t got = ::read(fd, text.data() + n, text.size() - n);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    n += static_cast<std::size_t>(got);
    if (n == text.size()) break;
  }
  ::close(fd);
  std::size_t begin = 0, end = n;
  while (begin < end && is_space(text[begin])) ++begin;
  while (end > begin && is_space(text[end - 1])) --end;
  const std::size_t digits = end - begin;
  bool ok = n < text.size() && digits % 2 == 0 && digits >= 2 * kKeyMinBytes && digits <= 2 * kKeyMaxBytes;
  for (std::size_t i = 0; ok && i < digits; i += 2) {
    const int hi = hex_value(text[begin + i]), lo = hex_value(text[begin + i + 1]);
    if (hi < 0 || lo < 0)
      ok = false;
    else
      key_[i / 2] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  sodium_memzero(text.data(), text.size());
  if (!ok) {
    sodium_memzero(key_.data(), key_.size());
    error = "--key-file " + path +
            ": must hold 64 to 128 hex digits (a key of 32 to 64 bytes), e.g. from "
            "`openssl rand -hex 32`";
    return false;
  }
  size_ = digits / 2;
  return true;
}

void KeyAuth::random(std::span<std::uint8_t> out) noexcept {
  if (sodium_ready()) randombytes_buf(out.data(), out.size());  // the OS random source (getrandom)
}

void KeyAuth::mac(std::span<const std::uint8_t> message, protocol::Mac& out) const noexcept {
  static_assert(protocol::kMacBytes == crypto_auth_hmacsha256_BYTES);
  crypto_auth_hmacsha256_state st;
  crypto_auth_hmacsha256_init(&st, key_.data(), size_);
  crypto_auth_hmacsha256_update(&st, message.data(), message.size());
  crypto_auth_hmacsha256_final(&st, out.data());
  sodium_memzero(&st, sizeof st);
}

bool KeyAuth::equal(const protocol::Mac& a, const protocol::Mac& b) const noexcept {
  return crypto_verify_32(a.data(), b.data()) == 0;  // constant time
}

bool is_loopback_address(const std::string& address) {
  if (address == "localhost") return true;
  in_addr v4{};
  if (::inet_pton(AF_INET, address.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (::inet_pton(AF_INET6, address.c_str(), &v6) == 1) {
    if (IN6_IS_ADDR_LOOPBACK(&v6)) return true;
    return IN6_IS_ADDR_V4MAPPED(&v6) && v6.s6_addr[12] == 127;
  }
  return false;
}

}  // namespace smc::hardware
