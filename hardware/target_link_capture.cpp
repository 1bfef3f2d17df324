// TargetLink's side of the triggered capture (target_link.h, target_capture.h): arming and commands
// beside the request queue, the CAPTURE_STATUS answers, and the capture put together from its
// CAPTURE_DATA frames.
#include "hardware/protocol/idl.h"
#include "hardware/target_link.h"
#include "hardware/target_link_internal.h"

namespace smc::hardware {

using namespace smc::protocol;

namespace {

QVector<QString> channel_names(const QVector<ChannelInfo>& channels) {
  QVector<QString> out;
  for (const auto& c : channels) out.push_back(c.name);
  return out;
}

QString trigger_text(const CaptureStatus& st, const QVector<ChannelInfo>& channels) {
  const QString name =
      st.channel < channels.size() ? channels[st.channel].name : QStringLiteral("channel %1").arg(st.channel);
  return QStringLiteral("%1 %2 %3 (%4)")
      .arg(name, QString::fromUtf8(EnumInfo<CaptureEdge>::values[static_cast<int>(st.edge)]))
      .arg(static_cast<double>(st.level), 0, 'g', 9)
      .arg(QString::fromUtf8(EnumInfo<CaptureMode>::values[static_cast<int>(st.mode)]));
}

}  // namespace

void TargetLink::arm_capture(const CaptureRequest& request) {
  if (state_ != LinkState::ready && state_ != LinkState::running && state_ != LinkState::faulted) {
    emit capture_failed(
        QStringLiteral("cannot arm a capture: the link is %1").arg(QString::fromUtf8(describe(state_))));
    return;
  }
  const QVector<QString> names = channel_names(channels_);
  if (const QString bad = check_capture_request(request, names, capture_capacity_); !bad.isEmpty()) {
    emit capture_failed(QStringLiteral("capture not armed: %1").arg(bad));
    return;
  }
  send_capture(frame_of(capture_arm_of(request, names)), static_cast<std::uint8_t>(MsgType::capture_arm));
}

void TargetLink::capture_command(CaptureAction action) {
  if (state_ != LinkState::ready && state_ != LinkState::running && state_ != LinkState::faulted) {
    emit capture_failed(
        QStringLiteral("no capture command: the link is %1").arg(QString::fromUtf8(describe(state_))));
    return;
  }
  send_capture(frame_of(CaptureCommand{action}), static_cast<std::uint8_t>(MsgType::capture_command));
}

void TargetLink::send_capture(const QByteArray& frame, std::uint8_t type) {
  // One at a time: a newer command replaces an unanswered one (its answer is then ignored).
  capture_pending_ = CapturePending{frame, type, 1, now_ms()};
  send_frame(frame);
}

void TargetLink::on_capture_refused(const Status& st) {
  // A STATUS naming a capture command: the target would not take it (no handshake, not authenticated,
  // or an older target that does not know it).
  if (capture_pending_ && capture_pending_->type == st.answers) capture_pending_.reset();
  emit capture_failed(
      QStringLiteral("the target refused %1: %2")
          .arg(QString::fromUtf8(message_name(st.answers)), QString::fromUtf8(describe(st.result))));
}

void TargetLink::on_message(const CaptureStatus& st) {
  if (st.capacity_samples > 0) capture_capacity_ = st.capacity_samples;
  if (st.answers != 0 && capture_pending_ && capture_pending_->type == st.answers) {
    capture_pending_.reset();
    if (st.result != CommandResult::ok)
      emit capture_failed(
          QStringLiteral("the target refused %1: %2 (its capture holds %3 samples: pre + post at most that)")
              .arg(QString::fromUtf8(message_name(st.answers)), QString::fromUtf8(describe(st.result)))
              .arg(st.capacity_samples));
  }
  if (st.state != CaptureState::idle) capture_trigger_ = trigger_text(st, channels_);
  // The transfer of the capture being put together is over (a later state, or a newer capture): what
  // has not come within run_end_timeout_ms is missing (a reply can overtake the last data frames).
  if (capture_asm_.active() &&
      (st.capture > capture_asm_.id() ||
       (st.capture == capture_asm_.id() && st.state != CaptureState::transferring)) &&
      capture_deadline_ms_ < 0)
    capture_deadline_ms_ = now_ms() + options_.run_end_timeout_ms;
  emit capture_status(st);
}

void TargetLink::on_message(const CaptureData& d) {
  if (d.channel_count != channels_.size()) {
    ++counters_.undecodable;  // does not match the header: not interpreted
    return;
  }
  CaptureResult done;
  const bool was = capture_asm_.active() && capture_asm_.id() == d.capture;
  if (capture_asm_.add(d, scales_, capture_trigger_, done)) deliver_capture(done);
  if (!was && capture_asm_.active()) capture_deadline_ms_ = -1;  // a new capture began
}

void TargetLink::deliver_capture(const CaptureResult& c) {
  if (!capture_asm_.active()) capture_deadline_ms_ = -1;
  emit capture_received(c);
}

void TargetLink::check_capture(qint64 now) {
  if (capture_deadline_ms_ >= 0 && now >= capture_deadline_ms_) {
    capture_deadline_ms_ = -1;
    CaptureResult c;
    if (capture_asm_.take(c)) emit capture_received(c);
  }
  if (!capture_pending_ || now - capture_pending_->since_ms <= options_.request_timeout_ms) return;
  if (capture_pending_->attempts <= options_.request_retries) {
    ++capture_pending_->attempts;
    ++counters_.retransmits;
    capture_pending_->since_ms = now;
    send_frame(capture_pending_->frame);
    return;
  }
  const QString what = QString::fromUtf8(message_name(capture_pending_->type));
  const int attempts = capture_pending_->attempts;
  capture_pending_.reset();
  emit capture_failed(QStringLiteral("no answer to %1 after %2 attempts").arg(what).arg(attempts));
}

void TargetLink::end_capture(const QString& why) {
  capture_deadline_ms_ = -1;
  if (capture_pending_) {
    capture_pending_.reset();
    emit capture_failed(why);
  }
  CaptureResult c;
  if (capture_asm_.take(c)) emit capture_received(c);
  capture_capacity_ = 0;
}

}  // namespace smc::hardware
