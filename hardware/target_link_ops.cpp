// TargetLink's operations: parameter upload with read-back and rollback, parameter reads, and the
// failure of an operation (target_link.h). Runs: target_link_runs.cpp.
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

QVector<ParamAssignment> table_assignments(const ParamSet& set, ParamTable table) {
  QVector<ParamAssignment> out;
  for (std::size_t row = 0; row < param_table_size(table); ++row) {
    const ParamId id{table, static_cast<std::uint16_t>(row)};
    double v = 0.0;
    if (read_param(set, id, v) == ParamStatus::ok) out.push_back({id, v});
  }
  return out;
}

QVector<ParamAssignment> param_assignments(const ParamSet& set, bool gains, bool drive, bool reference,
                                           bool excite) {
  QVector<ParamAssignment> out;
  if (gains) out += table_assignments(set, ParamTable::controller_gains);
  if (drive) out += table_assignments(set, ParamTable::drive);
  if (reference) out += table_assignments(set, ParamTable::reference);
  if (excite) out += table_assignments(set, ParamTable::excite);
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

void TargetLink::on_message(const ParamValue& pv) {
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
