#pragma once
// The host's side of the target's triggered capture (protocol/capture.h): what to arm, the capture
// put together from its CAPTURE_DATA frames, and its file.
//
// Inputs:  CAPTURE_DATA frames in any order, repeated or with some lost (CaptureAssembler::add), and
//          the channel scales of the TELEMETRY_HEADER.
// Outputs: a CaptureResult: every tick from trigger_tick - pre to trigger_tick + post - 1, the values
//          in physical units (wire value x scale), a mask of the samples received; the CSV of
//          write_capture_csv(), in the hardware-recording format (TelemetryRecorder, format 2) with
//          first_tick = the trigger tick, so t = 0 is the trigger, pre-trigger rows have t < 0, and
//          File > Open recording shows it as a run.
#include <QString>
#include <QVector>
#include <cstdint>

#include "hardware/protocol/capture.h"

namespace smc::hardware {

struct ChannelInfo;
struct TargetInfo;

/// A capture to arm (TargetLink::arm_capture); the channel by name, as in the TELEMETRY_HEADER.
struct CaptureRequest {
  QString channel;
  double level = 0.0;  ///< in the channel's unit
  protocol::CaptureEdge edge = protocol::CaptureEdge::rising;
  protocol::CaptureMode mode = protocol::CaptureMode::single;
  int pre_samples = 0;
  int post_samples = 1;
  std::uint32_t auto_ticks = 0;  ///< mode auto: force a capture after this many ticks without a trigger
};

/// "channel = NAME? ..." names the first field out of range ("" when the request is valid for
/// `channel_names` and a target holding `capacity` samples; capacity 0: not known yet).
QString check_capture_request(const CaptureRequest& r, const QVector<QString>& channel_names, int capacity);
/// The wire form (the channel's index in `channel_names`; call check_capture_request first).
protocol::CaptureArm capture_arm_of(const CaptureRequest& r, const QVector<QString>& channel_names);

/// One capture as the host received it.
struct CaptureResult {
  std::uint32_t id = 0;  ///< the target's capture number
  std::uint64_t trigger_tick = 0;
  int pre_samples = 0;    ///< sample pre is the trigger sample
  int total_samples = 0;  ///< pre + post
  protocol::CaptureCause cause = protocol::CaptureCause::level;
  int channel_count = 0;
  QVector<float> wire;       ///< sample-major wire values (total x channels)
  QVector<bool> received;    ///< per sample
  int received_samples = 0;  ///< count of true in `received`
  QVector<float> scales;     ///< per channel
  QString trigger;           ///< "theta_ref rising 0.5" (from the last CAPTURE_STATUS), for the file
  bool complete() const { return total_samples > 0 && received_samples == total_samples; }
  std::uint64_t tick(int sample) const {
    return trigger_tick - static_cast<std::uint64_t>(pre_samples) + sample;
  }
  /// Physical value (wire x scale).
  double value(int sample, int channel) const {
    return static_cast<double>(wire[sample * channel_count + channel]) * static_cast<double>(scales[channel]);
  }
};

/// Puts captures together from their frames; one capture at a time (a frame of another id starts a
/// new one, handing back the unfinished one).
class CaptureAssembler {
 public:
  /// Adds a frame (`trigger`: the text a capture it starts keeps). Returns true when `finished` holds a
  /// capture to deliver: this one complete, or an earlier one left incomplete by a frame of a newer one.
  bool add(const protocol::CaptureData& d, const QVector<float>& scales, const QString& trigger,
           CaptureResult& finished);
  /// The capture in progress, handed back as it is (e.g. the target said its transfer is over and
  /// frames are still missing, or the link was lost); false when none.
  bool take(CaptureResult& out);
  bool active() const { return active_; }
  std::uint32_t id() const { return current_.id; }

 private:
  CaptureResult current_;
  bool active_ = false;
};

/// Writes `c` as a hardware recording (format 2; see the top of this file). Empty on success, else
/// the reason naming the file.
QString write_capture_csv(const QString& path, const CaptureResult& c, const QVector<ChannelInfo>& channels,
                          const TargetInfo& target);

const char* describe(protocol::CaptureCause cause);

}  // namespace smc::hardware
