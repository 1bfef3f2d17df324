#pragma once
// Triggered capture (docs/protocol.md, "Triggered capture"): a scope on the target. The target keeps
// every control tick of an own-plant run (not decimated) in a ring of its own, looks for a trigger
// on one telemetry channel, freezes pre + post samples around it and sends them to the host in
// CAPTURE_DATA frames, at most one a tick and only while its output is nearly idle, so the
// run's TELEMETRY keeps its place.
//
//   H->T CAPTURE_ARM     {channel, level, edge, mode, pre, post, auto_ticks}  -> CAPTURE_STATUS
//   H->T CAPTURE_COMMAND {action: disarm | force | query}                      -> CAPTURE_STATUS
//   T->H CAPTURE_STATUS  the answer, and unsolicited (answers 0) at each change of state
//   T->H CAPTURE_DATA    samples offset .. offset + samples - 1 of capture `capture`; sample k at
//                        tick trigger_tick - pre + k (the trigger sample is k = pre)
// Trigger rule, with p the channel's previous sample and v this one (physical units, wire x scale):
// rising p < level <= v, falling p > level >= v, either one of the two; looked for once `pre`
// samples have been recorded since arming (or the run's start), so a capture always holds its `pre`.
// Their codecs are declared with every message's (messages.h) and defined in messages.cpp.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

#include "hardware/protocol/messages.h"

namespace smc::protocol {

enum class CaptureEdge : std::uint8_t { rising = 0, falling = 1, either = 2 };
/// single: one capture, then idle; normal: re-armed after each transfer; automatic ("auto"): as normal,
/// and a capture is forced after auto_ticks samples armed without a trigger (a scope's auto mode).
enum class CaptureMode : std::uint8_t { single = 0, normal = 1, automatic = 2 };
enum class CaptureAction : std::uint8_t { disarm = 0, force = 1, query = 2 };
/// idle: not armed; armed: recording, looking for the trigger; triggered: recording the post-trigger
/// samples; transferring: frozen, CAPTURE_DATA going out (then idle, or armed again).
enum class CaptureState : std::uint8_t { idle = 0, armed = 1, triggered = 2, transferring = 3 };
/// What triggered a capture: none (not yet), the level crossing, CAPTURE_COMMAND force, the auto timeout.
enum class CaptureCause : std::uint8_t { none = 0, level = 1, forced = 2, timeout = 3 };
inline constexpr std::uint8_t kCaptureEdgeCount = 3;
inline constexpr std::uint8_t kCaptureModeCount = 3;
inline constexpr std::uint8_t kCaptureActionCount = 3;
inline constexpr std::uint8_t kCaptureStateCount = 4;
inline constexpr std::uint8_t kCaptureCauseCount = 4;

struct CaptureArm {
  static constexpr MsgType kType = MsgType::capture_arm;
  std::uint8_t channel = 0;  ///< index in TELEMETRY_HEADER
  float level = 0.0f;        ///< in the channel's unit (after its scale)
  CaptureEdge edge = CaptureEdge::rising;
  CaptureMode mode = CaptureMode::single;
  std::uint16_t pre_samples = 0;   ///< samples before the trigger sample
  std::uint16_t post_samples = 1;  ///< from the trigger sample on (>= 1); pre + post <= capacity
  std::uint32_t auto_ticks = 0;    ///< mode auto: force a capture after this many samples armed (>= 1)
  friend bool operator==(const CaptureArm&, const CaptureArm&) = default;
};

struct CaptureCommand {
  static constexpr MsgType kType = MsgType::capture_command;
  CaptureAction action = CaptureAction::query;
  friend bool operator==(const CaptureCommand&, const CaptureCommand&) = default;
};

struct CaptureStatus {
  static constexpr MsgType kType = MsgType::capture_status;
  std::uint8_t answers = 0;  ///< CAPTURE_ARM or CAPTURE_COMMAND answered; 0: unsolicited
  CommandResult result = CommandResult::ok;
  CaptureState state = CaptureState::idle;
  CaptureMode mode = CaptureMode::single;
  CaptureEdge edge = CaptureEdge::rising;
  std::uint8_t channel = 0;
  float level = 0.0f;
  std::uint32_t capture = 0;           ///< captures triggered since the target's start (the last one's id)
  std::uint16_t capacity_samples = 0;  ///< the most pre + post this target holds (its channel count)
  std::uint16_t pre_samples = 0;       ///< of the last capture (a forced one may hold fewer than asked)
  std::uint16_t post_samples = 0;      ///< of the last capture (fewer when its run ended first)
  std::uint64_t trigger_tick = 0;      ///< of the last capture
  CaptureCause cause = CaptureCause::none;
  std::uint16_t sent_samples = 0;  ///< of the last capture, handed to the link so far
  friend bool operator==(const CaptureStatus&, const CaptureStatus&) = default;
};

inline constexpr std::size_t kCaptureDataFixedBytes = 21;
inline constexpr std::size_t kMaxCaptureDataValues = (kMaxPayload - kCaptureDataFixedBytes) / 4;  ///< 250

/// Samples of `channels` channels that fit one CAPTURE_DATA frame (12 channels: 20).
constexpr std::size_t max_capture_samples_per_frame(std::size_t channels) noexcept {
  return channels == 0 || channels > kMaxChannels
             ? 0
             : std::min<std::size_t>(255, kMaxCaptureDataValues / channels);
}

struct CaptureData {
  static constexpr MsgType kType = MsgType::capture_data;
  std::uint32_t capture = 0;       ///< the capture's id (CAPTURE_STATUS capture)
  std::uint64_t trigger_tick = 0;  ///< sample k is at tick trigger_tick - pre + k
  std::uint16_t pre_samples = 0;   ///< < total: the trigger sample is k = pre
  std::uint16_t total_samples = 0;
  std::uint16_t offset = 0;  ///< k of this frame's first sample; offset + samples <= total
  CaptureCause cause = CaptureCause::level;
  std::uint8_t channel_count = 0;  ///< 1 .. kMaxChannels, as in the TELEMETRY_HEADER
  std::uint8_t sample_count = 0;   ///< >= 1, channel_count * sample_count <= kMaxCaptureDataValues
  std::array<float, kMaxCaptureDataValues> values{};  ///< sample-major wire values (x scale: physical)
  float value(std::size_t sample, std::size_t channel) const noexcept {
    return values[sample * channel_count + channel];
  }
  /// Compares the used values bit for bit (so NaN == NaN here).
  friend bool operator==(const CaptureData& a, const CaptureData& b) noexcept;
};

const char* describe(CaptureState state) noexcept;

}  // namespace smc::protocol
