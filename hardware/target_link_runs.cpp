// TargetLink's runs: the start sequence, stop, telemetry, and the end of a run with its accounting
// (target_link.h). Every sample is accounted for: the target's RUN_END says how many samples and
// frames the run had, so losses at the start, in the middle and at the end are all counted; t = 0 is
// the run's first tick, whichever frames arrive.
#include <algorithm>

#include "hardware/target_link.h"
#include "hardware/target_link_internal.h"

namespace smc::hardware {

using namespace smc::protocol;

void TargetLink::start_run(const RunRequest& request) {
  if (state_ != LinkState::ready || op_ != Op::none || run_active_) {
    emit command_failed(
        state_ != LinkState::ready
            ? QStringLiteral("cannot start a run: the link is %1").arg(QString::fromUtf8(describe(state_)))
            : QStringLiteral("cannot start a run: another request is in progress"));
    return;
  }
  run_req_ = request;
  run_step_ = 0;
  op_ = Op::run_start;
  run_start_next(nullptr);
}

void TargetLink::run_start_next(const Status* answer) {
  if (answer) {
    const bool start_retried =
        run_step_ == 2 && answer->result == CommandResult::busy && answer->state == TargetState::running;
    if (answer->result != CommandResult::ok && !start_retried) {
      fail_op(QStringLiteral("the target refused %1: %2")
                  .arg(QString::fromUtf8(message_name(answer->answers)),
                       QString::fromUtf8(describe(answer->result))));
      return;
    }
    if (run_step_ == 1) run_tick_floor_ = answer->tick;  // the run cannot begin before this tick
    if (run_step_ == 2) {
      // ok: the tick of the run's first sample; busy (a retry, the first answer lost): since
      // protocol 3 the same tick, that of the running run's first sample.
      begin_running(answer->tick);
      return;
    }
    ++run_step_;
  }
  Request req;
  if (run_step_ == 0) {
    req.type = static_cast<std::uint8_t>(MsgType::select_controller);
    req.frame = frame_of(SelectController{run_req_.controller});
  } else if (run_step_ == 1) {
    req.type = static_cast<std::uint8_t>(MsgType::set_reference);
    req.frame = frame_of(SetReference{run_req_.reference});
  } else {
    req.type = static_cast<std::uint8_t>(MsgType::start_run);
    req.frame = frame_of(StartRun{run_req_.decimation, run_req_.samples_per_frame, run_req_.duration_ticks});
  }
  send_request(req);
}

std::uint32_t TargetLink::frame_samples() const {
  const auto most =
      static_cast<std::uint32_t>(max_samples_per_frame(static_cast<std::size_t>(channels_.size())));
  return run_req_.samples_per_frame == 0 ? most : std::min<std::uint32_t>(run_req_.samples_per_frame, most);
}

void TargetLink::begin_running(std::uint64_t first_tick) {
  request_done();
  op_ = Op::none;
  sequence_.restart();
  run_ = RunSummary{};
  run_.first_tick = first_tick;
  run_.decimation = run_req_.decimation;
  run_.tick_Hz = info_.tick_Hz;
  run_active_ = true;
  run_frames_ = 0;
  stop_sent_ = false;
  run_end_deadline_ms_ = -1;
  if (!run_req_.recording_path.isEmpty()) {
    std::vector<RecordedChannel> chans;
    for (const auto& c : channels_) chans.push_back({c.name, c.unit});
    // A run of known length: its samples; else (until stop) the recorder's reserve.
    const std::uint64_t expected = run_req_.duration_ticks / std::max<std::uint32_t>(run_req_.decimation, 1);
    if (!recorder_.open(run_req_.recording_path, chans, info_.tick_Hz, info_.firmware_id, first_tick,
                        expected))
      run_.recording_error = recorder_.error();
    run_.recording_path = run_req_.recording_path;
  }
  set_state(LinkState::running);
  emit run_started(first_tick);
}

void TargetLink::stop_run() {
  if (state_ != LinkState::running && state_ != LinkState::faulted) return;
  if (op_ != Op::none) fail_op(QStringLiteral("cancelled by stop"));
  if (run_active_) stop_sent_ = true;
  op_ = Op::stop;
  Request req;
  // A latched fault needs CLEAR_FAULT (a STOP stops, but acknowledges nothing); its answer is
  // handled as STOP's.
  const bool clear = state_ == LinkState::faulted;
  req.type = static_cast<std::uint8_t>(clear ? MsgType::clear_fault : MsgType::stop);
  req.frame = clear ? frame_of(ClearFault{}) : frame_of(Stop{});
  send_request(req);
}

void TargetLink::finish_run(const QString& end, const RunEnd* accounting) {
  if (!run_active_) return;
  run_active_ = false;
  run_end_deadline_ms_ = -1;
  run_.end = end;
  if (accounting) {
    run_.end_confirmed = true;
    run_.samples_expected = accounting->samples;
    run_.samples_missing = accounting->samples > run_.samples ? accounting->samples - run_.samples : 0;
    run_.frames_expected = accounting->frames;
    const std::uint64_t lost = accounting->frames > run_frames_ ? accounting->frames - run_frames_ : 0;
    // Losses the sequence numbers could not show (the first frames, the last ones) join the counters.
    counters_.lost_frames += lost - std::min(lost, run_.lost_frames);
    run_.lost_frames = lost;
    run_.last_tick = accounting->last_tick;
    if (accounting->first_tick != run_.first_tick && run_.recording_error.isEmpty())
      run_.recording_error = QStringLiteral("t = 0 was taken at tick %1, the target's first sample was at %2")
                                 .arg(run_.first_tick)
                                 .arg(accounting->first_tick);
  }
  if (recorder_.is_open()) {
    RecordingEnd e;
    e.end = run_.end;
    e.confirmed = run_.end_confirmed;
    e.samples_expected = run_.samples_expected;
    e.samples_received = run_.samples;
    e.samples_missing = run_.samples_missing;
    e.frames_expected = run_.frames_expected;
    e.frames_lost = run_.lost_frames;
    e.last_tick = run_.last_tick;
    recorder_.write_end(e);
  }
  recorder_.close();
  if (run_.recording_error.isEmpty()) run_.recording_error = recorder_.error();
  emit run_finished(run_);
}

void TargetLink::end_of_run_seen(const QString& end, LinkState next) {
  // The end STATUS came: the run's RUN_END follows it (or one of its repeats, after a heartbeat echo).
  if (run_end_deadline_ms_ < 0) run_end_deadline_ms_ = now_ms() + options_.run_end_timeout_ms;
  run_end_pending_ = end;
  run_end_next_ = next;
}

void TargetLink::check_run_end_deadline(qint64 now_ms) {
  if (!run_active_ || run_end_deadline_ms_ < 0 || now_ms < run_end_deadline_ms_) return;
  const QString end = QStringLiteral("%1 (end not confirmed: no RUN_END within %2 ms)")
                          .arg(run_end_pending_)
                          .arg(options_.run_end_timeout_ms);
  const LinkState next = run_end_next_;
  finish_run(end);
  if (state_ == LinkState::running) set_state(next);
}

void TargetLink::on_message(const RunEnd& e) {
  if (e.run == last_run_end_) return;  // a repeat of one already taken
  // Every answer to START_RUN lost, and no telemetry: the run is already over, and this is its end
  // (an older run's began before SET_REFERENCE was answered).
  if (!run_active_ && op_ == Op::run_start && run_step_ == 2 && e.first_tick >= run_tick_floor_)
    begin_running(e.first_tick);
  if (!run_active_ || e.first_tick < run_.first_tick) return;  // an older run's, repeated
  last_run_end_ = e.run;
  QString end;
  if (e.state == TargetState::faulted)
    end = QStringLiteral("fault: %1").arg(QString::fromUtf8(describe(e.fault)));
  else
    end = stop_sent_ ? QStringLiteral("stopped") : QStringLiteral("completed");
  finish_run(end, &e);
  if (e.state == TargetState::faulted)
    set_state(LinkState::faulted, QString::fromUtf8(describe(e.fault)));
  else if (state_ == LinkState::running)
    set_state(LinkState::ready);
}

void TargetLink::on_message(const Status& st) {
  emit status_received(st);
  if (st.answers == static_cast<std::uint8_t>(MsgType::get_stats)) return on_stats_refused(st);
  if (st.answers == static_cast<std::uint8_t>(MsgType::capture_arm) ||
      st.answers == static_cast<std::uint8_t>(MsgType::capture_command))
    return on_capture_refused(st);
  if (outstanding_ && st.answers == outstanding_->type && st.answers != 0) {
    switch (op_) {
      case Op::run_start:
        run_start_next(&st);
        return;
      case Op::stop:
        request_done();
        op_ = Op::none;
        if (st.result != CommandResult::ok) {
          emit command_failed(
              QStringLiteral("the target refused STOP: %1").arg(QString::fromUtf8(describe(st.result))));
          return;
        }
        if (run_active_) {
          end_of_run_seen(QStringLiteral("stopped"),
                          st.state == TargetState::faulted ? LinkState::faulted : LinkState::ready);
          return;  // the run ends on its RUN_END (before this answer, or a repeat of it)
        }
        set_state(st.state == TargetState::faulted ? LinkState::faulted : LinkState::ready);
        return;
      default:
        // A parameter request answered by STATUS: the target is not ready (no handshake) or faulted.
        fail_op(
            QStringLiteral("the target answered %1 with %2")
                .arg(QString::fromUtf8(message_name(st.answers)), QString::fromUtf8(describe(st.result))));
        return;
    }
  }
  if (st.answers != 0) return;  // a late duplicate answer
  if (state_ == LinkState::disconnected || state_ == LinkState::handshaking ||
      state_ == LinkState::connecting)
    return;
  if (st.state == TargetState::faulted) {
    const QString why = QString::fromUtf8(describe(st.fault));
    if (run_active_)
      end_of_run_seen(QStringLiteral("fault: %1").arg(why), LinkState::faulted);
    else
      set_state(LinkState::faulted, why);
  } else if (st.state == TargetState::idle) {
    if (run_active_)
      end_of_run_seen(stop_sent_ ? QStringLiteral("stopped") : QStringLiteral("completed"), LinkState::ready);
    else if (state_ == LinkState::running)
      set_state(LinkState::ready);
  }
}

void TargetLink::on_message(const Telemetry& t) {
  if (!run_active_) {
    // The answer to START_RUN was lost but the run is on: its telemetry proves it, and its sequence
    // number says where the run began (frame k starts k * samples-per-frame samples in).
    if (op_ == Op::run_start && run_step_ == 2)
      begin_running(t.tick - static_cast<std::uint64_t>(t.sequence) * frame_samples() * t.decimation);
    else
      return;
  }
  if (t.channel_count != channels_.size()) {
    ++counters_.undecodable;  // does not match the header: not interpreted
    return;
  }
  const std::uint32_t lost = sequence_.on_sequence(t.sequence);
  counters_.lost_frames += lost;
  counters_.sequence_gaps = sequence_.gaps();
  counters_.out_of_order = sequence_.out_of_order();
  ++counters_.telemetry_frames;
  counters_.samples += t.sample_count;
  ++run_frames_;
  run_.samples += t.sample_count;
  run_.lost_frames += lost;
  if (recorder_.is_open())
    recorder_.append(t.tick, t.decimation, t.channel_count, t.sample_count, t.values.data(),
                     scales_.constData());
  TelemetryBlock b;
  b.sequence = t.sequence;
  b.first_tick = t.tick;
  b.decimation = t.decimation;
  b.channel_count = t.channel_count;
  b.sample_count = t.sample_count;
  const std::size_t n = static_cast<std::size_t>(t.channel_count) * t.sample_count;
  b.values.resize(static_cast<qsizetype>(n));
  for (std::size_t k = 0; k < n; ++k)
    b.values[static_cast<qsizetype>(k)] =
        static_cast<double>(t.values[k]) *
        static_cast<double>(scales_[static_cast<qsizetype>(k % t.channel_count)]);
  emit telemetry_received(b);
}

}  // namespace smc::hardware
