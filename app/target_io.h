#pragma once
// The link and the pacing of the virtual target smc-target (POSIX: poll, termios, sockets).
//
// Inputs: LinkOptions (a serial device or a TCP port, speed, baud pacing, fault injection), a
//         TargetSession with its backend.
// Outputs: the session's frames on the link, through a bounded OutputQueue; status lines on stderr.
// Behaviour: every ~1 ms of wall time the ticks due at tick_Hz * speed run (catching up at most 50 ms
//         of them), then poll() handles input and output. TCP serves one client at a time; a
//         disconnect ends any run and the next client starts unhandshaken. Telemetry never blocks
//         control: a full queue drops whole TELEMETRY frames. docs/protocol.md, "The virtual target
//         smc-target", is the user's description.
#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "hardware/target/session.h"

namespace smc::app {

/// Exit codes of smc-target.
inline constexpr int kExitOk = 0;           ///< SIGINT / SIGTERM
inline constexpr int kExitIoError = 1;      ///< cannot open / bind, or the serial device went away
inline constexpr int kExitBadInput = 2;     ///< bad options or scenario
inline constexpr int kExitClosedAfter = 3;  ///< --close-after-ms: the link was cut on purpose

struct LinkOptions {
  std::string serial_path;  ///< either this ...
  int tcp_port = -1;        ///< ... or this (0: any free port)
  std::string bind_address = "127.0.0.1";
  double speed = 1.0;        ///< simulated seconds per wall second
  std::uint64_t baud = 0;    ///< outgoing bytes paced to baud / 10 per second; 0: unpaced
  double drop_pct = 0.0;     ///< of outgoing bytes, removed at random
  double corrupt_pct = 0.0;  ///< of outgoing bytes, one random bit pattern XORed in
  std::uint64_t seed = 1;
  long stall_at_ms = -1;     ///< in every run, this long after its start: freeze ...
  long stall_for_ms = 0;     ///< ... for this long
  long close_after_ms = -1;  ///< this long after a run starts: close the link, exit kExitClosedAfter
  std::size_t queue_bytes = std::size_t{1} << 20;
};

/// The bounded output queue: frames in, bytes out. Fault injection acts on the bytes as they are
/// queued (so a dropped frame never reaches it, and every queued byte goes out once).
class OutputQueue final : public target::ByteSink {
 public:
  OutputQueue(std::size_t capacity_bytes, double drop_pct, double corrupt_pct, std::uint64_t seed);

  bool write(std::span<const std::uint8_t> frame, bool droppable) override;

  std::span<const std::uint8_t> pending() const { return {buf_.data() + head_, buf_.size() - head_}; }
  void consume(std::size_t n);
  std::size_t size() const { return buf_.size() - head_; }
  void clear();

  std::uint64_t frames_dropped_full() const { return frames_dropped_full_; }
  std::uint64_t bytes_dropped() const { return bytes_dropped_; }
  std::uint64_t bytes_corrupted() const { return bytes_corrupted_; }

 private:
  std::size_t capacity_;
  double drop_p_;
  double corrupt_p_;
  std::mt19937_64 rng_;
  std::vector<std::uint8_t> buf_;
  std::size_t head_ = 0;
  std::uint64_t frames_dropped_full_ = 0;
  std::uint64_t bytes_dropped_ = 0;
  std::uint64_t bytes_corrupted_ = 0;
};

/// Runs the target until a signal (kExitOk), an I/O error (kExitIoError) or --close-after-ms
/// (kExitClosedAfter). `queue` must be the session's sink; `tick_Hz` the session's tick rate.
int run_target_link(const LinkOptions& options, target::TargetSession& session, OutputQueue& queue,
                    double tick_Hz);

}  // namespace smc::app
