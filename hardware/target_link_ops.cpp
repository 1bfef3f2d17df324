// TargetLink's operations: parameter upload with read-back and rollback, parameter reads, the run
// start sequence, stop, and the handling of their answers and of telemetry (target_link.h).
#include <array>
#include <cmath>

#include "hardware/protocol/params.h"
#include "hardware/target_link.h"
#include "hardware/target_link_internal.h"

namespace smc::hardware {

using namespace smc::protocol;

namespace {

QString key_of(ParamId id) {
  const auto* spec = param_spec(id);
  return spec ? QString::fromUtf8(spec->key)
              : QStringLiteral("parameter %1/%2").arg(static_cast<int>(id.table)).arg(id.row);
}

QString range_of(ParamId id) {
  const auto* spec = param_spec(id);
  if (!spec) return QStringLiteral("?");
  char buf[96];
  return QString::fromUtf8(control::format_range(*spec, buf, sizeof buf));
}

// A target with single-precision real_t answers the float it holds: that is the value written.
bool same_value(double held, double wanted) {
  if (std::isnan(held) && std::isnan(wanted)) return true;
  return held == wanted || held == static_cast<double>(static_cast<float>(wanted));
}

QString num(double v) {
  return QString::number(v, 'g', 10);
}

}  // namespace

QVector<ParamAssignment> param_assignments(const ParamSet& set, bool gains, bool drive, bool reference) {
  QVector<ParamAssignment> out;
  const auto add = [&](ParamTable table) {
    for (std::size_t row = 0; row < param_table_size(table); ++row) {
      const ParamId id{table, static_cast<std::uint16_t>(row)};
      double v = 0.0;
      if (read_param(set, id, v) == ParamStatus::ok) out.push_back({id, v});
    }
  };
  if (gains) add(ParamTable::controller_gains);
  if (drive) add(ParamTable::drive);
  if (reference) add(ParamTable::reference);
  return out;
}

// --- parameter upload --------------------------------------------------------------------------

void TargetLink::apply_params(const QVector<ParamAssignment>& values, bool validate_locally) {
  UploadResult r;
  if (state_ != LinkState::ready && state_ != LinkState::running) {
    r.message =
        QStringLiteral("not connected to a target (link %1)").arg(QString::fromUtf8(describe(state_)));
    emit upload_finished(r);
    return;
  }
  if (op_ != Op::none) {
    r.message = QStringLiteral("another request is in progress");
    emit upload_finished(r);
    return;
  }
  for (const auto& a : values) {
    const auto* spec = param_spec(a.id);
    if (!spec) {
      r.message = QStringLiteral("%1 is not a parameter of this build").arg(key_of(a.id));
      emit upload_finished(r);
      return;
    }
    if (!validate_locally) continue;
    if (const auto check = control::check_param(*spec, a.value); check != control::ParamCheck::ok) {
      r.message =
          QStringLiteral("%1 = %2 %3; allowed %4 (nothing sent)")
              .arg(key_of(a.id), num(a.value), QString::fromUtf8(control::describe(check)), range_of(a.id));
      emit upload_finished(r);
      return;
    }
  }
  if (values.isEmpty()) {
    r.ok = true;
    r.message = QStringLiteral("nothing to write");
    emit upload_finished(r);
    return;
  }
  upload_ = std::make_unique<Upload>();
  upload_->items = values;
  upload_->originals.resize(values.size());
  op_ = Op::upload;
  upload_next();
}

void TargetLink::finish_upload() {
  const UploadResult res = upload_->result;
  op_ = Op::none;
  upload_.reset();
  emit upload_finished(res);
}

void TargetLink::upload_next() {
  Upload& u = *upload_;
  const int n = static_cast<int>(u.items.size());
  Request req;
  if (u.phase == Upload::Phase::read && u.index == n) {
    u.phase = Upload::Phase::write;
    u.index = 0;
  }
  if (u.phase == Upload::Phase::read) {
    req.id = u.items[u.index].id;
    req.type = static_cast<std::uint8_t>(MsgType::param_read);
    req.frame = frame_of(ParamRead{req.id});
  } else if (u.phase == Upload::Phase::write) {
    if (u.index == n) {
      u.result.ok = true;
      u.result.written = u.written;
      u.result.message = QStringLiteral("%1 parameters written and read back").arg(u.written);
      finish_upload();
      return;
    }
    req.id = u.items[u.index].id;
    req.type = static_cast<std::uint8_t>(MsgType::param_write);
    req.frame = frame_of(ParamWrite{req.id, u.items[u.index].value});
  } else {  // rollback, from the last written value down
    if (u.index < 0) {
      u.result.rolled_back = u.rollback_problems.isEmpty();
      u.result.message += u.rollback_problems.isEmpty()
                              ? QStringLiteral("; the %1 values already written were restored").arg(u.written)
                              : QStringLiteral("; restoring failed: %1").arg(u.rollback_problems);
      u.result.written = 0;
      finish_upload();
      return;
    }
    req.id = u.items[u.index].id;
    req.type = static_cast<std::uint8_t>(MsgType::param_write);
    req.frame = frame_of(ParamWrite{req.id, u.originals[u.index]});
  }
  send_request(req);
}

void TargetLink::on_param_value(const ParamValue& pv) {
  const bool expected = outstanding_ && outstanding_->id == pv.id &&
                        (outstanding_->type == static_cast<std::uint8_t>(MsgType::param_read) ||
                         outstanding_->type == static_cast<std::uint8_t>(MsgType::param_write));
  if (!expected) return;  // a late answer to a request already retried and answered
  request_done();
  if (op_ == Op::read) {
    if (pv.status != ParamStatus::ok) {
      const QString why =
          QStringLiteral("cannot read %1: %2").arg(key_of(pv.id), QString::fromUtf8(describe(pv.status)));
      const auto values = read_values_;
      op_ = Op::none;
      emit params_read(values, why);
      return;
    }
    read_values_.push_back({pv.id, pv.value});
    read_next();
    return;
  }
  if (op_ != Op::upload || !upload_) return;
  Upload& u = *upload_;
  switch (u.phase) {
    case Upload::Phase::read:
      if (pv.status != ParamStatus::ok) {
        u.result.message = QStringLiteral("cannot read %1 from the target: %2 (nothing written)")
                               .arg(key_of(pv.id), QString::fromUtf8(describe(pv.status)));
        u.result.refused = pv.status;
        finish_upload();
        return;
      }
      u.originals[u.index++] = pv.value;
      break;
    case Upload::Phase::write: {
      const double wanted = u.items[u.index].value;
      if (pv.status != ParamStatus::ok || !same_value(pv.value, wanted)) {
        if (pv.status != ParamStatus::ok) {
          u.result.refused = pv.status;
          u.result.message = QStringLiteral("the target refused %1 = %2: %3 (allowed %4); it holds %5")
                                 .arg(key_of(pv.id), num(wanted), QString::fromUtf8(describe(pv.status)),
                                      range_of(pv.id), num(pv.value));
        } else {
          // The target took a different value: it must be restored like the ones before it.
          u.result.message = QStringLiteral("read-back mismatch: wrote %1 = %2, the target holds %3")
                                 .arg(key_of(pv.id), num(wanted), num(pv.value));
          ++u.written;
          ++u.index;
        }
        u.phase = Upload::Phase::rollback;
        u.index = u.written - 1;
        break;
      }
      ++u.written;
      ++u.index;
      break;
    }
    case Upload::Phase::rollback:
      if (pv.status != ParamStatus::ok || !same_value(pv.value, u.originals[u.index]))
        u.rollback_problems += QStringLiteral("%1 holds %2 (was %3) ")
                                   .arg(key_of(pv.id), num(pv.value), num(u.originals[u.index]));
      --u.index;
      break;
  }
  upload_next();
}

// --- reads -------------------------------------------------------------------------------------

void TargetLink::read_params(const QVector<ParamId>& ids) {
  if ((state_ != LinkState::ready && state_ != LinkState::running && state_ != LinkState::faulted) ||
      op_ != Op::none) {
    emit params_read({}, op_ != Op::none ? QStringLiteral("another request is in progress")
                                         : QStringLiteral("not connected to a target"));
    return;
  }
  read_ids_ = ids;
  read_values_.clear();
  op_ = Op::read;
  read_next();
}

void TargetLink::read_next() {
  if (read_values_.size() == read_ids_.size()) {
    op_ = Op::none;
    emit params_read(read_values_, QString());
    return;
  }
  Request req;
  req.id = read_ids_[read_values_.size()];
  req.type = static_cast<std::uint8_t>(MsgType::param_read);
  req.frame = frame_of(ParamRead{req.id});
  send_request(req);
}

// --- runs --------------------------------------------------------------------------------------

void TargetLink::start_run(const RunRequest& request) {
  if (state_ != LinkState::ready || op_ != Op::none) {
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
    if (run_step_ == 2) {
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

void TargetLink::begin_running(std::uint64_t tick) {
  request_done();
  op_ = Op::none;
  sequence_.restart();
  run_ = RunSummary{};
  run_active_ = true;
  if (!run_req_.recording_path.isEmpty()) {
    std::vector<RecordedChannel> chans;
    for (const auto& c : channels_) chans.push_back({c.name, c.unit});
    if (!recorder_.open(run_req_.recording_path, chans, info_.tick_Hz, info_.firmware_id))
      run_.recording_error = recorder_.error();
    run_.recording_path = run_req_.recording_path;
  }
  set_state(LinkState::running);
  emit run_started(tick);
}

void TargetLink::stop_run() {
  if (state_ != LinkState::running && state_ != LinkState::faulted) return;
  if (op_ != Op::none) fail_op(QStringLiteral("cancelled by stop"));
  op_ = Op::stop;
  Request req;
  // A latched fault needs CLEAR_FAULT (a STOP stops, but acknowledges nothing); its answer is
  // handled as STOP's.
  const bool clear = state_ == LinkState::faulted;
  req.type = static_cast<std::uint8_t>(clear ? MsgType::clear_fault : MsgType::stop);
  req.frame = clear ? frame_of(ClearFault{}) : frame_of(Stop{});
  send_request(req);
}

void TargetLink::finish_run(const QString& end) {
  if (!run_active_) return;
  run_active_ = false;
  recorder_.close();
  if (run_.recording_error.isEmpty()) run_.recording_error = recorder_.error();
  run_.end = end;
  emit run_finished(run_);
}

void TargetLink::on_status(const Status& st) {
  emit status_received(st);
  if (st.answers == static_cast<std::uint8_t>(MsgType::get_stats)) return on_stats_refused(st);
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
        if (run_active_) finish_run(QStringLiteral("stopped"));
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
    if (run_active_) finish_run(QStringLiteral("fault: %1").arg(why));
    set_state(LinkState::faulted, why);
  } else if (st.state == TargetState::idle) {
    if (run_active_) finish_run(QStringLiteral("completed"));
    if (state_ == LinkState::running) set_state(LinkState::ready);
  }
}

void TargetLink::on_telemetry(const Telemetry& t) {
  if (!run_active_) {
    // The answer to START_RUN was lost but the run is on: its telemetry proves it.
    if (op_ == Op::run_start && run_step_ == 2)
      begin_running(t.tick);
    else
      return;
  }
  if (t.channel_count != channels_.size()) {
    ++counters_.undecodable;  // does not match the header: not interpreted
    return;
  }
  const std::uint32_t lost = sequence_.on_sequence(t.sequence);
  counters_.lost_frames = sequence_.lost();
  counters_.sequence_gaps = sequence_.gaps();
  counters_.out_of_order = sequence_.out_of_order();
  ++counters_.telemetry_frames;
  counters_.samples += t.sample_count;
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

void TargetLink::fail_op(const QString& why) {
  const Op op = op_;
  op_ = Op::none;
  outstanding_.reset();
  switch (op) {
    case Op::none:
      break;
    case Op::upload: {
      UploadResult r = upload_ ? upload_->result : UploadResult{};
      r.ok = false;
      r.written = upload_ ? upload_->written : 0;
      r.message = why;
      if (r.written > 0)
        r.message += QStringLiteral(" (%1 values were written; read them back to know what the target holds)")
                         .arg(r.written);
      upload_.reset();
      emit upload_finished(r);
      break;
    }
    case Op::read:
      emit params_read(read_values_, why);
      break;
    case Op::run_start:
    case Op::stop:
      emit command_failed(why);
      break;
  }
}

}  // namespace smc::hardware
