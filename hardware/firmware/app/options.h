#pragma once
// The firmware's command line (semihosting SYS_GET_CMDLINE on mps2-an386; scripts/qemu-target builds
// it), e.g. "smc-firmware --mode plant --stats-ms 1000". The first word is the program name.
//   --mode plant|pil   plant (the default): the on-target plant is built, so own-plant runs and PIL
//                      runs are both possible; pil: no on-target plant (a faster start), PIL runs only
//                      (START_RUN mode own_plant is refused with invalid_value)
//   --condition nominal|inertia|dcload   the on-target plant's load condition (paper section 6)
//   --duration-ms N    the length of an own-plant run from t = 0 (default 2000, the paper's 2 s)
//   --stats-ms N       every N ms of target time, one line of counters to the debug console (0: off)
//   --fault-test       execute an undefined instruction after start-up: the HardFault handler must
//                      report it and exit with board::kExitFault (a test of the fault path)
#include <cstdint>

namespace smc::fw {

enum class Mode : std::uint8_t { plant, pil };
const char* mode_name(Mode mode) noexcept;

struct Options {
  Mode mode = Mode::plant;
  std::uint32_t condition = 0;  ///< 0 nominal, 1 high inertia, 2 DC-motor load (model::LoadCondition)
  double duration_s = 2.0;
  std::uint32_t stats_ms = 0;
  bool fault_test = false;
};

/// Parses `cmdline` (split in place at spaces). False on an unknown option or a bad value, with
/// `error` naming it (a pointer into cmdline or a literal).
bool parse_options(char* cmdline, Options& options, const char*& error) noexcept;

}  // namespace smc::fw
