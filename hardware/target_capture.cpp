#include "hardware/target_capture.h"

#include <cmath>
#include <vector>

#include "hardware/target_link.h"
#include "hardware/telemetry_recorder.h"

namespace smc::hardware {

using protocol::CaptureCause;
using protocol::CaptureMode;

const char* describe(CaptureCause cause) {
  switch (cause) {
    case CaptureCause::none:
      return "none";
    case CaptureCause::level:
      return "level";
    case CaptureCause::forced:
      return "forced";
    case CaptureCause::timeout:
      return "auto timeout";
  }
  return "?";
}

QString check_capture_request(const CaptureRequest& r, const QVector<QString>& channel_names, int capacity) {
  if (!channel_names.contains(r.channel))
    return QStringLiteral("channel = '%1': not a telemetry channel of the target (%2)")
        .arg(r.channel, QStringList(channel_names.begin(), channel_names.end()).join(QStringLiteral(", ")));
  if (!std::isfinite(r.level) || std::abs(r.level) > 3.0e38)
    return QStringLiteral("level = %1: allowed a finite float").arg(r.level);
  const int most = capacity > 0 ? capacity : 65535;
  if (r.post_samples < 1 || r.post_samples > most)
    return QStringLiteral("post = %1: allowed 1..%2").arg(r.post_samples).arg(most);
  if (r.pre_samples < 0 || r.pre_samples + r.post_samples > most)
    return QStringLiteral("pre = %1: allowed 0..%2 (pre + post <= %3, the target's capture buffer)")
        .arg(r.pre_samples)
        .arg(most - r.post_samples)
        .arg(most);
  if (r.mode == CaptureMode::automatic && r.auto_ticks < 1)
    return QStringLiteral("auto_ticks = 0: allowed 1..4294967295 in mode auto");
  return {};
}

protocol::CaptureArm capture_arm_of(const CaptureRequest& r, const QVector<QString>& channel_names) {
  protocol::CaptureArm m;
  m.channel = static_cast<std::uint8_t>(std::max<qsizetype>(0, channel_names.indexOf(r.channel)));
  m.level = static_cast<float>(r.level);
  m.edge = r.edge;
  m.mode = r.mode;
  m.pre_samples = static_cast<std::uint16_t>(r.pre_samples);
  m.post_samples = static_cast<std::uint16_t>(r.post_samples);
  m.auto_ticks = r.auto_ticks;
  return m;
}

bool CaptureAssembler::add(const protocol::CaptureData& d, const QVector<float>& scales,
                           const QString& trigger, CaptureResult& finished) {
  bool handed = false;
  if (active_ && d.capture != current_.id) handed = take(finished);  // a newer capture: the old one ends
  if (!active_) {
    current_ = CaptureResult{};
    current_.trigger = trigger;
    current_.id = d.capture;
    current_.trigger_tick = d.trigger_tick;
    current_.pre_samples = d.pre_samples;
    current_.total_samples = d.total_samples;
    current_.cause = d.cause;
    current_.channel_count = d.channel_count;
    current_.wire.fill(std::nanf(""), qsizetype{d.total_samples} * d.channel_count);
    current_.received.fill(false, d.total_samples);
    current_.scales = scales;
    current_.scales.resize(d.channel_count, 1.0f);
    active_ = true;
  }
  // A frame that disagrees with the capture it names (shape, trigger) is not interpreted.
  if (d.trigger_tick != current_.trigger_tick || d.total_samples != current_.total_samples ||
      d.pre_samples != current_.pre_samples || d.channel_count != current_.channel_count)
    return handed;
  for (int k = 0; k < d.sample_count; ++k) {
    const int s = d.offset + k;
    if (current_.received[s]) continue;  // a repeat
    current_.received[s] = true;
    ++current_.received_samples;
    for (int c = 0; c < d.channel_count; ++c)
      current_.wire[s * d.channel_count + c] = d.values[static_cast<std::size_t>(k) * d.channel_count + c];
  }
  if (current_.complete()) {
    if (handed) return true;  // cannot hand back two at once: the complete one waits for take()
    return take(finished);
  }
  return handed;
}

bool CaptureAssembler::take(CaptureResult& out) {
  if (!active_) return false;
  out = current_;
  active_ = false;
  return true;
}

QString write_capture_csv(const QString& path, const CaptureResult& c, const QVector<ChannelInfo>& channels,
                          const TargetInfo& target) {
  std::vector<RecordedChannel> chans;
  for (const auto& ch : channels) chans.push_back({ch.name, ch.unit});
  if (static_cast<int>(chans.size()) != c.channel_count)
    return QStringLiteral("%1: the capture has %2 channels, the target's header %3")
        .arg(path)
        .arg(c.channel_count)
        .arg(chans.size());
  TelemetryRecorder rec;
  const QString note = QStringLiteral("capture %1, trigger \"%2\", cause %3, pre %4, post %5")
                           .arg(c.id)
                           .arg(c.trigger, QString::fromUtf8(describe(c.cause)))
                           .arg(c.pre_samples)
                           .arg(c.total_samples - c.pre_samples);
  if (!rec.open(path, chans, target.tick_Hz, target.firmware_id, c.trigger_tick,
                static_cast<std::uint64_t>(c.total_samples), note))
    return rec.error();
  // Runs of received samples, each one append (consecutive ticks: decimation 1).
  for (int s = 0; s < c.total_samples;) {
    if (!c.received[s]) {
      ++s;
      continue;
    }
    int e = s;
    while (e < c.total_samples && c.received[e]) ++e;
    rec.append(c.tick(s), 1, static_cast<std::size_t>(c.channel_count), static_cast<std::size_t>(e - s),
               c.wire.constData() + static_cast<qsizetype>(s) * c.channel_count, c.scales.constData());
    s = e;
  }
  RecordingEnd end;
  const int missing = c.total_samples - c.received_samples;
  end.end =
      missing == 0
          ? QStringLiteral("completed")
          : QStringLiteral("capture incomplete: %1 of %2 samples missing").arg(missing).arg(c.total_samples);
  end.confirmed = true;  // the frames say how many samples the capture has
  end.samples_expected = static_cast<std::uint64_t>(c.total_samples);
  end.samples_received = static_cast<std::uint64_t>(c.received_samples);
  end.samples_missing = static_cast<std::uint64_t>(missing);
  const int per_frame = static_cast<int>(protocol::max_capture_samples_per_frame(c.channel_count));
  end.frames_expected =
      per_frame > 0 ? static_cast<std::uint64_t>((c.total_samples + per_frame - 1) / per_frame) : 0;
  int frames_lost = 0;  // frames of the fixed layout with no sample received
  for (int f = 0; per_frame > 0 && f * per_frame < c.total_samples; ++f) {
    bool any = false;
    for (int s = f * per_frame; s < std::min(c.total_samples, (f + 1) * per_frame); ++s)
      any = any || c.received[s];
    if (!any) ++frames_lost;
  }
  end.frames_lost = static_cast<std::uint64_t>(frames_lost);
  end.last_tick = c.tick(c.total_samples - 1);
  rec.write_end(end);
  rec.close();
  return rec.error();
}

}  // namespace smc::hardware
