#pragma once
// The target's triggered capture (protocol/capture.h, docs/protocol.md "Triggered capture"): a ring
// of every control tick's telemetry values, a trigger on one channel, and the frozen capture handed
// out frame by frame. Target code: no Qt, no heap, no exceptions, no RTTI; the storage is the
// caller's (a static array on the firmware).
//
// Inputs:  CAPTURE_ARM / CAPTURE_COMMAND (arm, command), one on_sample(values, tick) per control tick
//          of an own-plant run, on_run_start / on_run_end, and frame_sent() for each CAPTURE_DATA the
//          link took.
// Outputs: CAPTURE_STATUS contents (status), the next CAPTURE_DATA (next_frame); the calls that
//          change the state return true so that the session reports it (an unsolicited STATUS).
// Algorithm: every sample goes into slot w of a ring of N = storage / channels samples (w = w + 1
//          mod N) while armed or triggered. Armed: once `pre` samples of this run are in the ring, the
//          sample v (channel value x scale) triggers on the edge through `level` from the previous
//          sample p (rising p < level <= v, falling p > level >= v), or on a pending force, or in auto
//          mode after auto_ticks samples armed. The trigger sample is the first of `post`; after the
//          last the ring is frozen and its pre + post newest samples are the capture, sent oldest
//          first. A run that ends while triggered completes the capture with the samples it has.
//          After the transfer: single mode idle, else armed again with an empty ring (the samples
//          before the freeze are not contiguous with the ones after it).
#include <cstddef>
#include <cstdint>
#include <span>

#include "hardware/protocol/capture.h"
#include "hardware/protocol/messages.h"

namespace smc::target {

class Capture {
 public:
  /// `storage`: the ring's floats (empty: no capture; CAPTURE_ARM is answered invalid_value).
  explicit Capture(std::span<float> storage) noexcept : storage_(storage) {}

  /// The most samples (pre + post) of `channels` channels the storage holds (at most 65535).
  std::size_t capacity(std::size_t channels) const noexcept;
  /// Starts over with these settings: ok, or invalid_value (a channel the header lacks, pre + post
  /// above the capacity, no storage). A transfer in progress is abandoned.
  protocol::CommandResult arm(const protocol::CaptureArm& m,
                              const protocol::TelemetryHeader& header) noexcept;
  /// disarm: idle (any state); force: the next sample triggers (armed; busy when idle); query: ok.
  protocol::CommandResult command(protocol::CaptureAction action) noexcept;

  /// A run starts: the ring is empty again (pre-trigger samples are of this run).
  void on_run_start() noexcept;
  /// One control tick of an own-plant run (`values`: the telemetry channels, wire values). True when
  /// the state changed (triggered, or complete).
  bool on_sample(std::span<const float> values, std::uint64_t tick) noexcept;
  /// The run ended: a triggered capture completes with the post samples it has. True when it did.
  bool on_run_end() noexcept;
  /// The link is gone: idle, nothing to send.
  void reset() noexcept;

  /// Transferring: the next CAPTURE_DATA into `out` (false: nothing to send).
  bool next_frame(protocol::CaptureData& out) const noexcept;
  /// The frame of next_frame() was taken by the link. True when it was the last (the state changed).
  bool frame_sent() noexcept;

  void status(protocol::CaptureStatus& s) const noexcept;
  protocol::CaptureState state() const noexcept { return state_; }

 private:
  void trigger(protocol::CaptureCause cause, std::uint64_t tick) noexcept;
  void complete() noexcept;
  void restart_ring() noexcept;

  std::span<float> storage_;
  protocol::CaptureArm arm_{};
  float scale_ = 1.0f;        ///< of the trigger channel
  std::size_t channels_ = 0;  ///< values per sample
  std::size_t capacity_ = 0;  ///< samples in the ring

  protocol::CaptureState state_ = protocol::CaptureState::idle;
  std::size_t write_ = 0;          ///< the next slot
  std::size_t recorded_ = 0;       ///< samples in the ring since arming or the run's start (<= capacity)
  std::uint32_t armed_ticks_ = 0;  ///< samples seen while armed (auto mode)
  bool have_prev_ = false;
  float prev_ = 0.0f;
  bool force_pending_ = false;

  // The last capture.
  std::uint32_t id_ = 0;
  std::uint16_t pre_ = 0, post_ = 0;
  std::uint64_t trigger_tick_ = 0;
  protocol::CaptureCause cause_ = protocol::CaptureCause::none;
  std::size_t first_slot_ = 0;  ///< slot of its sample 0 (frozen)
  std::uint16_t sent_ = 0;
};

}  // namespace smc::target
