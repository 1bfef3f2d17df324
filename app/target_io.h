#pragma once
// The link and the pacing of the virtual target smc-target (POSIX: poll, termios, sockets).
//
// Inputs: LinkOptions (a serial device or a TCP port, speed, baud pacing, fault injection), a
//         TargetSession with its backend.
// Outputs: the session's frames on the link, through a bounded OutputQueue; status lines on stderr.
// Behaviour: every ~1 ms of wall time the ticks due at tick_Hz * speed run (catching up at most 50 ms
//         of them), then poll() handles input and output. TCP serves one client at a time; a
//         disconnect ends any run and the next client starts unhandshaken. Telemetry never blocks
//         control: a full queue drops whole TELEMETRY frames; replies go ahead of telemetry. Input is
//         read only while its replies are sure to fit; a TCP client whose replies do not move for
//         kStuckReplyMs is disconnected, so is one without a complete handshake after
//         handshake_timeout_ms or silent for idle_timeout_ms between runs. docs/protocol.md, "The virtual
//         target smc-target", is the user's description.
#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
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

/// Ticks the virtual target's triggered capture holds (pre + post at most; protocol/capture.h).
inline constexpr std::size_t kCaptureSamples = 8192;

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
  /// TCP: a client that has not completed HELLO (and, with a key, authentication) this long after
  /// connecting is disconnected, so a silent connection cannot hold the target (0: never).
  long handshake_timeout_ms = 2000;
  /// TCP: a client that has sent no byte this long while no run is on is disconnected (0: never;
  /// during a run the drive's watchdog ends the run first).
  long idle_timeout_ms = 10000;
};

/// Bytes of whole frames in a ring of fixed capacity, allocated once: memory never grows with the
/// traffic. The frames' lengths are kept alongside (fault injection may have shortened a frame).
class FrameRing {
 public:
  explicit FrameRing(std::size_t capacity_bytes) : buf_(capacity_bytes) {}

  std::size_t capacity() const { return buf_.size(); }
  std::size_t size() const { return size_; }  ///< bytes queued
  bool fits(std::size_t n) const { return size_ + n <= buf_.size(); }
  bool has_frame() const { return !lengths_.empty(); }
  void push(std::span<const std::uint8_t> frame);  ///< fits(frame.size()) must hold
  /// The next frame's length, once; a frame marked discarded is consumed here, unsent (0: none left).
  std::size_t pop_length();
  /// Marks the oldest queued frames discarded until at most `keep` bytes of frames remain (the
  /// bytes of a frame already popped are not counted); returns how many, and `kept` the frames left.
  std::size_t discard_oldest(std::size_t keep, std::size_t& kept);
  std::span<const std::uint8_t> front() const;  ///< the queued bytes up to the wrap
  void consume(std::size_t n);
  void clear();

 private:
  std::vector<std::uint8_t> buf_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  static constexpr std::uint16_t kDiscarded = 0x8000;  ///< flag in lengths_ (frames are <= 1034)
  std::deque<std::uint16_t> lengths_;                  ///< bounded by the bytes: no frame queued is empty
};

/// The output queue: frames in, bytes out, in two bounded rings. Replies and status (every frame not
/// droppable) go ahead of telemetry, but a frame that has started going out is finished first, so a
/// reply waits at most one frame (1034 bytes) behind telemetry. One exception keeps the protocol's
/// order at a run's end (its telemetry, then the unsolicited STATUS): that STATUS, and replies after
/// it, wait for the run's telemetry still queued, of which a paced link keeps only the newest
/// kMaxFrameSize bytes (the older frames are dropped, counted in telemetry_trimmed: a sequence gap). Full: a
/// TELEMETRY frame is dropped whole (counted; the host sees a sequence gap); a reply is refused (counted) -
/// run_target_link reads input only while the reply ring has room for the worst case it could cause, so a
/// refused reply means a bug or a tick-made reply (an end-of-run STATUS, a PIL_COMMAND) with the ring full of
/// replies the client did not read. Fault injection acts on each frame's bytes as it is queued (so a
/// dropped frame never reaches it, and every queued byte goes out once).
class OutputQueue final : public target::ByteSink {
 public:
  static constexpr std::size_t kReplyCapacity = std::size_t{64} << 10;
  /// The most reply bytes one frame can cause: HELLO -> HELLO + TELEMETRY_HEADER + AUTH_CHALLENGE.
  static constexpr std::size_t kMaxReplyBytesPerFrame = 3 * protocol::kMaxFrameSize;
  /// The most reply bytes one received byte can cause (the smallest frame is kFrameOverhead bytes).
  static constexpr std::size_t kReplyBytesPerInputByte =
      (kMaxReplyBytesPerFrame + protocol::kFrameOverhead - 1) / protocol::kFrameOverhead;

  /// `end_of_run_keep_bytes`: the telemetry kept ahead of the end-of-run STATUS (see write()); a
  /// paced link keeps one maximum frame, an unpaced one (which drains at once) everything.
  OutputQueue(std::size_t telemetry_capacity_bytes, double drop_pct, double corrupt_pct, std::uint64_t seed,
              std::size_t end_of_run_keep_bytes = SIZE_MAX);

  bool write(std::span<const std::uint8_t> frame, bool droppable) override;
  std::size_t backlog() const override { return size(); }

  /// The next bytes to send: the rest of the frame in progress, else the next reply's, else the next
  /// telemetry frame's (up to the ring's wrap). Empty: nothing queued.
  std::span<const std::uint8_t> pending();
  void consume(std::size_t n);  ///< n <= pending().size()
  std::size_t size() const { return replies_.size() + telemetry_.size(); }
  std::size_t reply_bytes() const { return replies_.size(); }
  std::size_t reply_free() const { return replies_.capacity() - replies_.size(); }
  /// How many input bytes may be read now without ever overflowing the reply ring (the decoder may
  /// hold part of a frame already: two largest replies are kept in reserve for it).
  std::size_t input_allowance() const;
  void clear();

  std::uint64_t frames_dropped_full() const { return frames_dropped_full_; }
  std::uint64_t replies_refused() const { return replies_refused_; }
  std::uint64_t telemetry_trimmed() const { return telemetry_trimmed_; }  ///< at a run's end
  std::uint64_t reply_bytes_sent() const { return reply_bytes_sent_; }
  /// TCP clients disconnected for not reading (kStuckReplyMs); counted here, where the summary is.
  void count_client_dropped() { ++clients_dropped_; }
  std::uint64_t clients_dropped() const { return clients_dropped_; }
  std::uint64_t bytes_dropped() const { return bytes_dropped_; }
  std::uint64_t bytes_corrupted() const { return bytes_corrupted_; }

 private:
  std::size_t end_keep_;
  double drop_p_;
  double corrupt_p_;
  std::mt19937_64 rng_;
  FrameRing replies_;
  FrameRing telemetry_;
  FrameRing* current_ = nullptr;  ///< the ring of the frame in progress
  std::size_t current_left_ = 0;  ///< its bytes still to send
  std::size_t barrier_ = 0;       ///< telemetry frames to start before the next reply (a run's end)
  std::array<std::uint8_t, protocol::kMaxFrameSize> scratch_{};
  std::uint64_t frames_dropped_full_ = 0;
  std::uint64_t replies_refused_ = 0;
  std::uint64_t telemetry_trimmed_ = 0;
  std::uint64_t reply_bytes_sent_ = 0;
  std::uint64_t clients_dropped_ = 0;
  std::uint64_t bytes_dropped_ = 0;
  std::uint64_t bytes_corrupted_ = 0;
};

/// A TCP client that has not taken a byte of its replies for this long (it does not read) is
/// disconnected: it would hold the target, whose input it can no longer reach, for ever.
inline constexpr long kStuckReplyMs = 1000;

/// Runs the target until a signal (kExitOk), an I/O error (kExitIoError) or --close-after-ms
/// (kExitClosedAfter). `queue` must be the session's sink; `tick_Hz` the session's tick rate.
int run_target_link(const LinkOptions& options, target::TargetSession& session, OutputQueue& queue,
                    double tick_Hz);

}  // namespace smc::app
