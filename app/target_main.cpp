// smc-target: the virtual target. It speaks the link protocol (docs/protocol.md) on a serial device
// or a TCP port and runs control/ against the model/ plant, paced in real time (or faster).
#include <CLI/CLI.hpp>
#ifdef __linux__
#include <sys/prctl.h>
#endif
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "app/scenario_args.h"
#include "app/target_backend.h"
#include "app/target_io.h"
#include "hardware/key_auth.h"
#include "hardware/target/session.h"

namespace {

// "MIN:MAX" -> (MIN, MAX); false on anything else.
bool parse_range(const std::string& text, double& lo, double& hi) {
  const auto colon = text.find(':', text.empty() ? 0 : 1);  // a leading '-' is a sign
  if (colon == std::string::npos) return false;
  try {
    std::size_t used = 0;
    lo = std::stod(text.substr(0, colon), &used);
    if (used != colon) return false;
    const std::string rest = text.substr(colon + 1);
    hi = std::stod(rest, &used);
    if (used != rest.size()) return false;
  } catch (const std::exception&) {
    return false;
  }
  return std::isfinite(lo) && std::isfinite(hi) && lo < hi;
}

// "T_MS:D_MS" -> (T, D); false on anything else.
bool parse_stall(const std::string& text, long& at_ms, long& for_ms) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return false;
  try {
    std::size_t used = 0;
    at_ms = std::stol(text.substr(0, colon), &used);
    if (used != colon) return false;
    const std::string rest = text.substr(colon + 1);
    for_ms = std::stol(rest, &used);
    if (used != rest.size()) return false;
  } catch (const std::exception&) {
    return false;
  }
  return at_ms >= 0 && for_ms >= 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace smc;
  const std::string version = std::string("smc-target ") + SMC_VERSION;
  CLI::App app{
      "smc-target - the virtual target of SMC Workbench: the link protocol on a serial device or TCP,\n"
      "control/ against the simulated plant in real time (docs/protocol.md, \"The virtual target\")."};
  app.set_version_flag("--version", version);
  app.footer(
      "Exit codes: 0 stopped by SIGINT/SIGTERM; 1 I/O error (cannot open or listen, serial device gone);\n"
      "2 bad options or scenario; 3 the link was closed by --close-after-ms.\n"
      "Ready line on stderr: \"smc-target: ready on PATH\" or \"smc-target: listening on ADDR:PORT\".");

  app::LinkOptions link;
  app::ScenarioArgs scenario_args;
  std::string firmware_id = version;
  std::string stall;
  long watchdog_ms = 200;
  long frame_timeout_ms = 50;
  auto* serial =
      app.add_option("--serial", link.serial_path, "Serial device (or pty) to speak on, e.g. /dev/pts/5");
  auto* tcp = app.add_option("--tcp", link.tcp_port, "TCP port to listen on (0: any free port, printed)")
                  ->check(CLI::Range(0, 65535));
  serial->excludes(tcp);
  tcp->excludes(serial);
  app.add_option("--bind", link.bind_address, "Address to listen on with --tcp")->capture_default_str();
  app::add_scenario_options(&app, scenario_args, false);
  app.add_option("--speed", link.speed, "Simulated seconds per wall second (e.g. 4)")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 1000.0));
  app.add_option("--firmware-id", firmware_id, "Identity sent in HELLO (at most 31 bytes)")
      ->capture_default_str();
  app.add_option("--watchdog-ms", watchdog_ms, "Heartbeat watchdog during a run")
      ->capture_default_str()
      ->check(CLI::Range(1L, 3600000L));
  app.add_option("--frame-timeout-ms", frame_timeout_ms,
                 "A received frame not complete this long after its header is dropped and the decoder "
                 "resyncs (below the watchdog, so heartbeats behind a truncated frame still count)")
      ->capture_default_str()
      ->check(CLI::Range(1L, 60000L));
  app.add_option("--baud", link.baud,
                 "Pace the outgoing bytes to N/10 bytes/s (0: unpaced; a pty ignores baud)")
      ->capture_default_str();
  app.add_option("--queue-bytes", link.queue_bytes,
                 "Bound of the telemetry queue in bytes (replies and status have their own 64 KiB)")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{2048}, std::size_t{1} << 30));
  app.add_option("--drop-bytes", link.drop_pct, "Fault injection: drop this percentage of outgoing bytes")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--corrupt-bytes", link.corrupt_pct,
                 "Fault injection: corrupt this percentage of outgoing bytes")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--seed", link.seed, "Seed of the fault injection")->capture_default_str();
  app.add_option("--stall-ms-at", stall,
                 "T_MS:D_MS - in every run, T_MS after its start freeze (no reading, writing or ticking) for "
                 "D_MS; the stalled ticks are not caught up");
  app.add_option("--close-after-ms", link.close_after_ms,
                 "Close the link this long after a run starts (also when the run has ended by then) and "
                 "exit with code 3 (a crash or unplug)")
      ->check(CLI::Range(0L, 86400000L));
  // Hard limits (control/drive_limits.h): fixed for the process, never writable over the link.
  // Defaults from the paper machine: |i*| = |(8.8 A, 15 A)| = 17.4 A, V_dc/sqrt(3) = 173 V.
  control::DriveLimits limits;
  limits.i_max_A = 20;
  limits.i_trip_A = 25;
  limits.v_max_V = 200;
  limits.omega_max_rad_per_s = 200;
  std::string travel = "-50:50";
  double run_limit_s = 600;
  app.add_option("--limit-current-A", limits.i_max_A,
                 "Hard limit of the current command vector |(i*_dse, i*_qse)|, A (clamped)")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 1e4));
  app.add_option("--limit-trip-current-A", limits.i_trip_A,
                 "Measured stator current that trips the drive (overcurrent), A; >= --limit-current-A")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 1e4));
  app.add_option("--limit-voltage-V", limits.v_max_V, "Hard limit of the voltage command vector, V (clamped)")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 1e5));
  app.add_option("--limit-speed-rad-per-s", limits.omega_max_rad_per_s,
                 "Measured speed that trips the drive (overspeed), rad/s")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 1e5));
  app.add_option("--limit-travel-rad", travel,
                 "MIN:MAX - measured angle outside trips the drive (travel_limit)")
      ->capture_default_str();
  app.add_option("--limit-run-s", run_limit_s,
                 "Longest run in simulated seconds; longer trips the drive (run_length)")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 1e7));
  std::string key_file;
  app.add_option("--key-file", key_file,
                 "Pre-shared key (64-128 hex digits, mode 0600): every session must authenticate with it");
  app.add_option("--handshake-timeout-ms", link.handshake_timeout_ms,
                 "TCP: disconnect a client without a complete handshake (HELLO, authentication) after this")
      ->capture_default_str()
      ->check(CLI::Range(0L, 3600000L));
  app.add_option("--idle-timeout-ms", link.idle_timeout_ms,
                 "TCP: disconnect a client that sends nothing this long between runs (0: never)")
      ->capture_default_str()
      ->check(CLI::Range(0L, 86400000L));
  bool exit_with_parent = false;
  app.add_flag("--exit-with-parent", exit_with_parent,
               "Stop (as on SIGTERM) when the process that started this one dies, so a crashed test or "
               "script leaves no target behind (Linux)");
  const pid_t parent = getppid();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : app::kExitBadInput;
  }
  if (exit_with_parent) {
#ifdef __linux__
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) return 0;  // the parent died before the request took effect
#else
    std::cerr << "smc-target: note: --exit-with-parent works on Linux only\n";
    (void)parent;
#endif
  }
  if (link.serial_path.empty() && link.tcp_port < 0) {
    std::cerr << "error: give --serial PATH or --tcp PORT\n";
    return app::kExitBadInput;
  }
  if (!stall.empty() && !parse_stall(stall, link.stall_at_ms, link.stall_for_ms)) {
    std::cerr << "error: --stall-ms-at takes T_MS:D_MS (whole milliseconds), got '" << stall << "'\n";
    return app::kExitBadInput;
  }
  if (firmware_id.size() > protocol::kFirmwareIdMax) {
    std::cerr << "error: --firmware-id is longer than " << protocol::kFirmwareIdMax << " bytes\n";
    return app::kExitBadInput;
  }

  if (!parse_range(travel, limits.theta_min_rad, limits.theta_max_rad)) {
    std::cerr << "error: --limit-travel-rad takes MIN:MAX with MIN < MAX (rad), got '" << travel << "'\n";
    return app::kExitBadInput;
  }
  if (const std::string why = control::check_limits(limits); !why.empty()) {
    std::cerr << "error: hard limits: " << why << " (--limit-trip-current-A must be >= --limit-current-A)\n";
    return app::kExitBadInput;
  }
  hardware::KeyAuth key;
  if (!key_file.empty()) {
    std::string why;
    if (!key.load(key_file, why)) {  // the message names the file, never its content
      std::cerr << "error: " << why << "\n";
      return app::kExitBadInput;
    }
  }
  const bool loopback = !link.serial_path.empty() || hardware::is_loopback_address(link.bind_address);

  auto scenario = app::resolve_scenario(scenario_args);
  if (!scenario) return app::kExitBadInput;
  if (scenario->sim.output_divider != 1.0)
    std::cerr << "smc-target: note: sim.output_divider set to 1 (the host chooses the decimation)\n";
  if (const auto errors = model::validate_scenario(*scenario); !errors.empty()) {
    for (const auto& e : errors) std::cerr << "error: " << e << "\n";
    return app::kExitBadInput;
  }
  {  // the run-length limit in the drive's (position) ticks
    const double ticks = run_limit_s * static_cast<double>(scenario->drive.f_current_Hz) /
                         static_cast<double>(scenario->drive.position_divider);
    limits.max_run_ticks = static_cast<std::uint64_t>(std::max(1.0, std::ceil(ticks)));
  }
  app::SimBackend backend(*scenario, limits);
  const double tick_Hz = backend.tick_Hz();
  if (std::abs(tick_Hz - std::round(tick_Hz)) > 1e-9 || tick_Hz < 1.0) {
    std::cerr << "error: the tick rate f_current_Hz / position_divider = " << tick_Hz
              << " Hz is not a whole number of hertz\n";
    return app::kExitBadInput;
  }

  target::TargetConfig config;
  config.firmware_id = firmware_id.c_str();
  config.tick_Hz = static_cast<std::uint32_t>(std::lround(tick_Hz));
  // The drive's watchdog counts its own ticks; the host heartbeats in wall time. At --speed S a wall
  // millisecond is S simulated ones, so the watchdog's simulated time scales with S to keep its
  // wall-clock patience (and a stall, which stops the ticks, never trips it).
  config.watchdog_us = static_cast<std::uint64_t>(
      std::llround(static_cast<double>(watchdog_ms) * 1000.0 * (link.speed > 0.0 ? link.speed : 1.0)));
  config.ramp_ticks = std::max<std::uint32_t>(1, config.tick_Hz / 100);            // 10 ms of ticks
  config.frame_timeout_us = static_cast<std::uint64_t>(frame_timeout_ms) * 1000u;  // wall time, like now_us
  // No run without an authenticated session beyond loopback; with a key, never without one.
  config.auth = &key;
  config.auth_required = key.has_key() || !loopback;
  // The triggered capture's ring: kCaptureSamples ticks of every channel (1.6 s at 5 kHz, 384 KiB).
  std::vector<float> capture_ring(app::kCaptureSamples * backend.channels().channel_count);
  config.capture_storage = capture_ring;
  if (!loopback && !key.has_key())
    std::cerr << "smc-target: WARNING: listening on " << link.bind_address
              << ", beyond loopback, without --key-file: anyone who reaches this port can connect.\n"
                 "smc-target: WARNING: runs, parameter writes and every other control command are refused\n"
                 "smc-target: WARNING: (STATUS unauthenticated) until started with --key-file.\n";
  app::OutputQueue queue(link.queue_bytes, link.drop_pct, link.corrupt_pct, link.seed,
                         link.baud > 0 ? protocol::kMaxFrameSize : SIZE_MAX);
  target::TargetSession session(config, backend, queue, backend.initial_params(), scenario->controller);
  std::cerr << version << ": scenario " << scenario->name << ", " << config.tick_Hz << " ticks/s, speed "
            << link.speed << ", watchdog " << watchdog_ms << " ms, "
            << (key.has_key()          ? "authentication required (key file)"
                : config.auth_required ? "no key: control refused"
                                       : "no authentication (loopback)")
            << "; limits " << limits.i_max_A << " A (trip " << limits.i_trip_A << " A), " << limits.v_max_V
            << " V, " << limits.omega_max_rad_per_s << " rad/s, travel [" << limits.theta_min_rad << ", "
            << limits.theta_max_rad << "] rad, run " << run_limit_s << " s" << std::endl;
  const int code = app::run_target_link(link, session, queue, tick_Hz);
  const auto& c = session.counters();
  std::cerr << "smc-target: " << c.runs << " runs, " << c.telemetry_sent << " telemetry frames sent, "
            << c.telemetry_dropped << " dropped (queue full), " << c.captures << " captures in "
            << c.capture_frames << " CAPTURE_DATA frames, " << queue.replies_refused() << " replies refused, "
            << queue.telemetry_trimmed() << " trimmed at a run's end, " << queue.clients_dropped()
            << " clients dropped for not reading, " << c.auth_ok << " authentications, " << c.auth_refused
            << " refused, " << c.unauthenticated << " commands refused unauthenticated, "
            << session.decoder_counters().crc_errors << " CRC errors in, " << queue.bytes_dropped()
            << " bytes dropped and " << queue.bytes_corrupted() << " corrupted on purpose" << std::endl;
  return code;
}
