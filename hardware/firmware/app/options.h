#pragma once
// The firmware's command line (semihosting SYS_GET_CMDLINE on mps2-an386; scripts/qemu-target builds
// it), e.g. "smc-firmware --mode plant --stats-ms 1000". The first word is the program name.
//   --mode plant|pil   where the plant runs: on the target (plant, the default) or on the host
//                      (pil, processor in the loop). The stub backend only records it.
//   --stats-ms N       every N ms of target time, one line of counters to the debug console (0: off)
//   --fault-test       execute an undefined instruction after start-up: the HardFault handler must
//                      report it and exit with board::kExitFault (a test of the fault path)
#include <cstdint>

namespace smc::fw {

enum class Mode : std::uint8_t { plant, pil };
const char* mode_name(Mode mode) noexcept;

struct Options {
  Mode mode = Mode::plant;
  std::uint32_t stats_ms = 0;
  bool fault_test = false;
};

/// Parses `cmdline` (split in place at spaces). False on an unknown option or a bad value, with
/// `error` naming it (a pointer into cmdline or a literal).
bool parse_options(char* cmdline, Options& options, const char*& error) noexcept;

}  // namespace smc::fw
