#pragma once
// Arm semihosting ("Semihosting for AArch32 and AArch64", v2.0): requests to the debugger or emulator
// through `bkpt 0xAB`. QEMU answers them itself with -semihosting-config enable=on,target=native.
// Used for what a board without a console needs from its host: the command line (scripts pass options),
// diagnostic text (to QEMU's stderr) and the exit code (QEMU exits with it).
//
// Without a debugger or emulator attached, `bkpt` halts a real core (or HardFaults): call these only
// on a board that runs under semihosting (mps2-an386 under QEMU).
#include <cstddef>

namespace smc::cortex_m {

/// SYS_GET_CMDLINE: the command line into buf (NUL-terminated); its length, 0 when there is none or
/// it does not fit.
std::size_t semihost_cmdline(char* buf, std::size_t size) noexcept;
/// SYS_WRITE0: a NUL-terminated text to the host's debug console (QEMU: its stderr).
void semihost_write(const char* text) noexcept;
/// SYS_EXIT_EXTENDED (ADP_Stopped_ApplicationExit, code): QEMU exits with `code`. Falls back to
/// SYS_EXIT (exit code 0, or 1 for any code but 0) where the extended call is not supported.
[[noreturn]] void semihost_exit(int code) noexcept;

}  // namespace smc::cortex_m
