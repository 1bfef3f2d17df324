#pragma once
// A line of diagnostic text in a fixed buffer (no printf on the firmware: it would pull in the heap
// and ~20 kB of formatting code). Appends past the end are cut, the line stays NUL-terminated.
#include <array>
#include <cstddef>
#include <cstdint>

namespace smc::fw {

class Line {
 public:
  Line& operator<<(const char* text) noexcept;
  Line& operator<<(std::uint64_t value) noexcept;  ///< decimal
  const char* c_str() const noexcept { return buf_.data(); }

 private:
  std::array<char, 320> buf_{};
  std::size_t size_ = 0;
};

}  // namespace smc::fw
