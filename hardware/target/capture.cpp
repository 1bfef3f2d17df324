#include "hardware/target/capture.h"

#include <algorithm>

namespace smc::target {

using protocol::CaptureAction;
using protocol::CaptureCause;
using protocol::CaptureEdge;
using protocol::CaptureMode;
using protocol::CaptureState;
using protocol::CommandResult;

std::size_t Capture::capacity(std::size_t channels) const noexcept {
  if (channels == 0) return 0;
  return std::min<std::size_t>(storage_.size() / channels, 0xFFFF);
}

CommandResult Capture::arm(const protocol::CaptureArm& m, const protocol::TelemetryHeader& header) noexcept {
  const std::size_t channels = header.channel_count;
  const std::size_t cap = capacity(channels);
  if (m.channel >= channels || cap == 0 || std::size_t{m.pre_samples} + m.post_samples > cap ||
      m.post_samples == 0)
    return CommandResult::invalid_value;
  arm_ = m;
  scale_ = header.channels[m.channel].scale;
  channels_ = channels;
  capacity_ = cap;
  state_ = CaptureState::armed;
  restart_ring();
  return CommandResult::ok;
}

CommandResult Capture::command(CaptureAction action) noexcept {
  switch (action) {
    case CaptureAction::disarm:
      state_ = CaptureState::idle;
      force_pending_ = false;
      return CommandResult::ok;
    case CaptureAction::force:
      if (state_ == CaptureState::idle) return CommandResult::busy;  // nothing armed to force
      if (state_ == CaptureState::armed) force_pending_ = true;
      return CommandResult::ok;
    case CaptureAction::query:
      return CommandResult::ok;
  }
  return CommandResult::invalid_value;
}

void Capture::restart_ring() noexcept {
  write_ = 0;
  recorded_ = 0;
  armed_ticks_ = 0;
  have_prev_ = false;
  force_pending_ = false;
}

void Capture::on_run_start() noexcept {
  if (state_ != CaptureState::armed) return;
  const bool force = force_pending_;  // a force given between runs takes the new run's first sample
  restart_ring();
  force_pending_ = force;
}

bool Capture::on_sample(std::span<const float> values, std::uint64_t tick) noexcept {
  if (state_ != CaptureState::armed && state_ != CaptureState::triggered) return false;
  if (values.size() < channels_) return false;  // not this channel list: not recorded
  std::copy_n(values.begin(), channels_, storage_.begin() + static_cast<std::ptrdiff_t>(write_ * channels_));
  write_ = write_ + 1 == capacity_ ? 0 : write_ + 1;
  const std::size_t before = recorded_;  // samples in the ring before this one
  recorded_ = std::min(recorded_ + 1, capacity_);

  if (state_ == CaptureState::triggered) {
    if (++post_ == arm_.post_samples) complete();
    return state_ != CaptureState::triggered;
  }
  const float v = values[arm_.channel] * scale_;
  const float level = arm_.level;
  const bool pre_full = before >= arm_.pre_samples;
  ++armed_ticks_;
  CaptureCause cause = CaptureCause::none;
  if (force_pending_) {
    cause = CaptureCause::forced;
  } else if (pre_full && have_prev_) {
    const bool rising = prev_ < level && level <= v;
    const bool falling = prev_ > level && level >= v;
    if ((arm_.edge == CaptureEdge::rising && rising) || (arm_.edge == CaptureEdge::falling && falling) ||
        (arm_.edge == CaptureEdge::either && (rising || falling)))
      cause = CaptureCause::level;
  }
  if (cause == CaptureCause::none && pre_full && arm_.mode == CaptureMode::automatic &&
      armed_ticks_ >= arm_.auto_ticks)
    cause = CaptureCause::timeout;
  prev_ = v;
  have_prev_ = true;
  if (cause == CaptureCause::none) return false;
  // A forced capture may come before the ring holds `pre` samples: it keeps those it has.
  pre_ = static_cast<std::uint16_t>(std::min<std::size_t>(arm_.pre_samples, before));
  trigger(cause, tick);
  return true;
}

void Capture::trigger(CaptureCause cause, std::uint64_t tick) noexcept {
  ++id_;
  cause_ = cause;
  trigger_tick_ = tick;
  force_pending_ = false;
  post_ = 1;  // the trigger sample
  sent_ = 0;
  state_ = CaptureState::triggered;
  if (post_ == arm_.post_samples) complete();
}

void Capture::complete() noexcept {
  const std::size_t total = std::size_t{pre_} + post_;
  first_slot_ = (write_ + capacity_ - total) % capacity_;
  sent_ = 0;
  state_ = CaptureState::transferring;
}

bool Capture::on_run_end() noexcept {
  if (state_ != CaptureState::triggered) return false;
  complete();
  return true;
}

void Capture::reset() noexcept {
  state_ = CaptureState::idle;
  force_pending_ = false;
}

bool Capture::next_frame(protocol::CaptureData& out) const noexcept {
  const std::size_t total = std::size_t{pre_} + post_;
  if (state_ != CaptureState::transferring || sent_ >= total) return false;
  const std::size_t n = std::min(protocol::max_capture_samples_per_frame(channels_), total - sent_);
  if (n == 0) return false;
  out.capture = id_;
  out.trigger_tick = trigger_tick_;
  out.pre_samples = pre_;
  out.total_samples = static_cast<std::uint16_t>(total);
  out.offset = sent_;
  out.cause = cause_;
  out.channel_count = static_cast<std::uint8_t>(channels_);
  out.sample_count = static_cast<std::uint8_t>(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t slot = (first_slot_ + sent_ + k) % capacity_;
    std::copy_n(storage_.begin() + static_cast<std::ptrdiff_t>(slot * channels_), channels_,
                out.values.begin() + static_cast<std::ptrdiff_t>(k * channels_));
  }
  return true;
}

bool Capture::frame_sent() noexcept {
  if (state_ != CaptureState::transferring) return false;
  const std::size_t total = std::size_t{pre_} + post_;
  const std::size_t n = std::min(protocol::max_capture_samples_per_frame(channels_), total - sent_);
  sent_ = static_cast<std::uint16_t>(sent_ + n);
  if (sent_ < total) return false;
  if (arm_.mode == CaptureMode::single) {
    state_ = CaptureState::idle;
  } else {
    state_ = CaptureState::armed;
    restart_ring();
  }
  return true;
}

void Capture::status(protocol::CaptureStatus& s) const noexcept {
  s.state = state_;
  s.mode = arm_.mode;
  s.edge = arm_.edge;
  s.channel = arm_.channel;
  s.level = arm_.level;
  s.capture = id_;
  s.capacity_samples = static_cast<std::uint16_t>(capacity_);
  s.pre_samples = pre_;
  s.post_samples = post_;
  s.trigger_tick = trigger_tick_;
  s.cause = cause_;
  s.sent_samples = sent_;
}

}  // namespace smc::target
