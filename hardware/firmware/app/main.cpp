// smc-firmware: the SMC Workbench target on an MCU board (today the emulated mps2-an386): the link
// protocol's target session (hardware/target/session.h) over the board's UART, and the control tick.
//
// Interrupt-vs-main-loop rule:
//   * Control timer interrupt (board::init(kControlHz), 10 kHz, highest priority): control_tick_isr()
//     runs the drive's tick, DriveBackend::control_tick() (control::Drive with the on-target plant,
//     or on the host's PIL readings), and measures it. Nothing of the session runs there; what the
//     two share is listed in app/drive_backend.h (SPSC rings, the gain mailbox, atomic counters).
//   * Main loop (everything else; any instruction of it may be interrupted):
//       1. received bytes: UART RX ring -> session.on_bytes(bytes, now_us);
//       2. session ticks: during an own-plant run, one session.on_tick(now_us) per sample the
//          interrupt produced (one per position-controller tick); otherwise one per position tick
//          (tick_Hz = kControlHz / kPositionDivider = 5 kHz) counted from the control ticks, so the
//          session's clock follows the control interrupt's; at most kMaxCatchUpTicks behind;
//       3. frames from the session -> UartSink -> UART TX ring (sent by board::idle());
//          TELEMETRY frames are dropped (counted) when the ring is full, every other frame waits;
//       4. board::idle(): sleep until the next interrupt.
// No heap, no exceptions, no RTTI, no printf; every object is static.
#include <cstdint>
#include <span>

#include "control/drive_params.h"
#include "hardware/firmware/app/drive_backend.h"
#include "hardware/firmware/app/options.h"
#include "hardware/firmware/app/text.h"
#include "hardware/firmware/app/uart_sink.h"
#include "hardware/firmware/board.h"
#include "hardware/target/session.h"

namespace {

using namespace smc;

constexpr std::uint32_t kControlHz = 10000;    // the current-loop rate: the control interrupt
constexpr std::uint32_t kPositionDivider = 2;  // control ticks per session (position-controller) tick
constexpr std::uint32_t kTickHz = kControlHz / kPositionDivider;
constexpr std::uint64_t kMaxCatchUpTicks = kTickHz / 20;  // 50 ms, as smc-target
constexpr int kExitUsage = 2;
// The rates the parameter tables default to are the ones this firmware runs (writes of others are
// read_only).
constexpr control::DriveParams kDriveDefaults{};  // (GCC 12 does not fold DriveParams{}.x in place)
static_assert(kDriveDefaults.f_current_Hz == control::real_t(kControlHz));
static_assert(kDriveDefaults.position_divider == control::real_t(kPositionDivider));

// The triggered capture's ring: kCaptureSamples ticks (205 ms at 5 kHz) of the 12 channels, 48 KiB.
constexpr std::size_t kCaptureSamples = 1024;
float g_capture[kCaptureSamples * fw::kTelemetryChannelCount];

constexpr target::TargetConfig kConfig{.firmware_id = SMC_FIRMWARE_ID,
                                       .tick_Hz = kTickHz,
                                       .watchdog_us = 200000,
                                       .ramp_ticks = kTickHz / 100,
                                       .capture_storage = std::span<float>(g_capture)};
static_assert(sizeof(SMC_FIRMWARE_ID) - 1 <= protocol::kFirmwareIdMax);

fw::DriveBackend g_backend(kControlHz, kPositionDivider);
fw::UartSink g_sink;
target::TargetSession g_session(kConfig, g_backend, g_sink, protocol::ParamSet{},
                                control::ControllerKind::hosm);

// Execution profile of the control interrupt, in board::cycles() (written by the interrupt only).
volatile std::uint32_t g_isr_max_cycles = 0;

struct LoopCounters {
  std::uint64_t session_ticks = 0;     // session.on_tick() calls
  std::uint64_t ticks_skipped = 0;     // session ticks dropped after falling kMaxCatchUpTicks behind
  std::uint32_t tick_max_cycles = 0;   // the longest session.on_tick()
  std::uint32_t bytes_max_cycles = 0;  // the longest session.on_bytes()
};

void report(const fw::Options& options, const LoopCounters& c, std::uint64_t now_us) {
  const board::UartCounters u = board::uart_counters();
  fw::Line line;
  line << "smc-firmware: t " << now_us / 1000 << " ms, mode " << fw::mode_name(options.mode) << ", stack "
       << board::stack_high_water_bytes() << "/" << board::stack_size_bytes() << " B, control isr max "
       << g_isr_max_cycles << " cycles, on_tick max " << c.tick_max_cycles << ", on_bytes max "
       << c.bytes_max_cycles << ", session ticks " << c.session_ticks << " (" << c.ticks_skipped
       << " skipped), rx " << u.rx_bytes << " B (" << u.rx_dropped << " dropped, " << u.rx_overruns
       << " overruns), tx " << u.tx_bytes << " B, telemetry dropped " << g_sink.telemetry_dropped() << "\n";
  board::debug_write(line.c_str());
}

}  // namespace

// The control interrupt: the drive's tick, timed. See the rule at the top of this file.
extern "C" void control_tick_isr() noexcept {
  const std::uint32_t t0 = board::cycles();
  g_backend.control_tick();
  const std::uint32_t dt = board::cycles() - t0;
  if (dt > g_isr_max_cycles) g_isr_max_cycles = dt;
}

int main() {
  fw::Options options;
  {
    static char cmdline[256];
    board::cmdline(cmdline, sizeof cmdline);
    const char* error = nullptr;
    if (!fw::parse_options(cmdline, options, error)) {
      fw::Line line;
      line << "smc-firmware: bad option: " << error << "\n";
      board::debug_write(line.c_str());
      return kExitUsage;
    }
  }
  // The on-target plant (its exact-step table is built here, before the control interrupt starts).
  model::LoadParams load{};
  load.condition = static_cast<double>(options.condition);
  load.T0_N_m = 0.0;
  if (options.condition == 1) load.J_added_kg_m2 = 0.06;  // model::load_preset: a flywheel equal to the rotor
  if (options.condition == 2) load.T0_N_m = 0.25 * 14.96;  // 25 % of rated torque (judgement 12)
  if (options.mode == fw::Mode::plant && !g_backend.setup(load, options.duration_s)) {
    board::debug_write("smc-firmware: the on-target plant cannot be set up\n");
    return board::kExitFault;
  }
  if (!board::init(kControlHz)) {
    board::debug_write("smc-firmware: the board cannot tick at the control rate\n");
    return board::kExitFault;
  }
  {
    fw::Line line;
    line << kConfig.firmware_id << ": mode " << fw::mode_name(options.mode) << ", load condition "
         << options.condition << ", control " << kControlHz << " Hz, session " << kTickHz << " ticks/s\n";
    board::debug_write(line.c_str());
  }
  if (options.fault_test) __asm__ volatile("udf #0");  // -> HardFault -> report, exit kExitFault

  LoopCounters counters;
  std::uint64_t next_report_us = options.stats_ms * 1000ull;
  for (;;) {
    // 1. Received bytes.
    std::uint8_t rx[256];
    for (std::size_t n; (n = board::uart_read(rx)) > 0;) {
      const std::uint32_t t0 = board::cycles();
      g_session.on_bytes(std::span<const std::uint8_t>(rx, n), board::time_us());
      const std::uint32_t dt = board::cycles() - t0;
      if (dt > counters.bytes_max_cycles) counters.bytes_max_cycles = dt;
    }
    // 2. Session ticks: during an own-plant run one per sample of the drive, else by the clock.
    const std::uint64_t due = board::control_ticks() / kPositionDivider;
    if (g_session.state() == protocol::TargetState::running &&
        g_session.mode() == protocol::RunMode::own_plant) {
      while (g_backend.sample_ready() && g_session.state() == protocol::TargetState::running) {
        const std::uint32_t t0 = board::cycles();
        g_session.on_tick(board::time_us());
        const std::uint32_t dt = board::cycles() - t0;
        if (dt > counters.tick_max_cycles) counters.tick_max_cycles = dt;
      }
      counters.session_ticks = due;
    }
    if (due - counters.session_ticks > kMaxCatchUpTicks) {
      counters.ticks_skipped += due - counters.session_ticks - kMaxCatchUpTicks;
      counters.session_ticks = due - kMaxCatchUpTicks;
    }
    for (; counters.session_ticks < due; ++counters.session_ticks) {
      const std::uint32_t t0 = board::cycles();
      g_session.on_tick(board::time_us());
      const std::uint32_t dt = board::cycles() - t0;
      if (dt > counters.tick_max_cycles) counters.tick_max_cycles = dt;
    }
    // Diagnostics (slow: a semihosting call), between the work.
    if (options.stats_ms > 0) {
      const std::uint64_t now_us = board::time_us();
      if (now_us >= next_report_us) {
        report(options, counters, now_us);
        next_report_us = now_us + options.stats_ms * 1000ull;
      }
    }
    // 4. Sleep until the next interrupt (3. happened inside the session's calls).
    board::idle();
  }
}
