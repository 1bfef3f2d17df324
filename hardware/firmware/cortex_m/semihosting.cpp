#include "hardware/firmware/cortex_m/semihosting.h"

#include <cstdint>

namespace smc::cortex_m {

namespace {

constexpr std::uint32_t kSysWrite0 = 0x04;
constexpr std::uint32_t kSysGetCmdline = 0x15;
constexpr std::uint32_t kSysExit = 0x18;
constexpr std::uint32_t kSysExitExtended = 0x20;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;
constexpr std::uint32_t kAdpStoppedRunTimeErrorUnknown = 0x20023;

// r0 = operation, r1 = parameter (a value or the address of a parameter block); the result in r0.
// The "memory" clobber: the host may read and write the parameter block.
std::uint32_t call(std::uint32_t op, const void* arg) noexcept {
  std::uint32_t result;
  __asm__ volatile("mov r0, %1\n mov r1, %2\n bkpt 0xAB\n mov %0, r0"
                   : "=r"(result)
                   : "r"(op), "r"(arg)
                   : "r0", "r1", "memory");
  return result;
}

}  // namespace

std::size_t semihost_cmdline(char* buf, std::size_t size) noexcept {
  if (buf == nullptr || size == 0) return 0;
  buf[0] = '\0';
  // In: the buffer and its size; out: the length written (without the NUL).
  std::uint32_t block[2] = {static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(buf)),
                            static_cast<std::uint32_t>(size)};
  if (call(kSysGetCmdline, block) != 0) {
    buf[0] = '\0';
    return 0;
  }
  const std::size_t n = block[1];
  if (n >= size) {
    buf[0] = '\0';
    return 0;
  }
  buf[n] = '\0';
  return n;
}

void semihost_write(const char* text) noexcept {
  if (text != nullptr) call(kSysWrite0, text);
}

void semihost_exit(int code) noexcept {
  const std::uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(code)};
  call(kSysExitExtended, block);
  // Not supported: the plain call only tells success from failure.
  call(kSysExit, reinterpret_cast<const void*>(static_cast<std::uintptr_t>(
                     code == 0 ? kAdpStoppedApplicationExit : kAdpStoppedRunTimeErrorUnknown)));
  for (;;) __asm__ volatile("wfi");
}

}  // namespace smc::cortex_m
