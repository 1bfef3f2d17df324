#include "hardware/firmware/app/text.h"

namespace smc::fw {

Line& Line::operator<<(const char* text) noexcept {
  for (; text != nullptr && *text != '\0' && size_ + 1 < buf_.size(); ++text) buf_[size_++] = *text;
  buf_[size_] = '\0';
  return *this;
}

Line& Line::operator<<(std::uint64_t value) noexcept {
  char digits[21];
  std::size_t n = 0;
  do {
    digits[n++] = static_cast<char>('0' + value % 10);
    value /= 10;
  } while (value != 0);
  while (n > 0 && size_ + 1 < buf_.size()) buf_[size_++] = digits[--n];
  buf_[size_] = '\0';
  return *this;
}

}  // namespace smc::fw
