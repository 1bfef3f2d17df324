#include "app/link_capture.h"

#include <QDir>
#include <algorithm>
#include <cstdio>

namespace smc::app {

using protocol::CaptureState;

void CaptureRun::connect(hardware::TargetLink& link, const QString& out_dir,
                         const hardware::CaptureRequest& request, std::function<void()> on_armed,
                         std::function<void(int)> done) {
  link_ = &link;
  out_dir_ = out_dir;
  request_ = request;
  on_armed_ = std::move(on_armed);
  done_ = std::move(done);
  QObject::connect(&link, &hardware::TargetLink::capture_failed, [this](const QString& why) {
    std::fprintf(stderr, "smc-link: %s\n", qPrintable(why));
    if (!armed_ || !run_over_) finish(1);
  });
  QObject::connect(&link, &hardware::TargetLink::capture_status, [this](const protocol::CaptureStatus& st) {
    if (st.answers == static_cast<std::uint8_t>(protocol::MsgType::capture_arm) &&
        st.result == protocol::CommandResult::ok && !armed_) {
      armed_ = true;
      std::fprintf(stderr, "smc-link: capture armed (%s, holds up to %u samples)\n",
                   qPrintable(request_.channel), static_cast<unsigned>(st.capacity_samples));
      if (on_armed_) on_armed_();
      return;
    }
    triggered_ = st.state == CaptureState::triggered;
    if (st.state == CaptureState::triggered || st.state == CaptureState::transferring)
      announced_ = std::max(announced_, st.capture);
  });
  QObject::connect(&link, &hardware::TargetLink::capture_received,
                   [this](const hardware::CaptureResult& c) { on_capture(c); });
  QObject::connect(&poll_, &QTimer::timeout, [this] { poll(); });
}

void CaptureRun::on_capture(const hardware::CaptureResult& c) {
  received_ = std::max(received_, c.id);
  announced_ = std::max(announced_, c.id);
  const bool single = request_.mode == protocol::CaptureMode::single;
  const QString name =
      single && written_ == 0 ? QStringLiteral("capture.csv") : QStringLiteral("capture-%1.csv").arg(c.id);
  const QString path = QDir(out_dir_).filePath(name);
  if (const QString err = hardware::write_capture_csv(path, c, link_->channels(), link_->target());
      !err.isEmpty()) {
    std::fprintf(stderr, "smc-link: %s\n", qPrintable(err));
    failed_ = true;
    return;
  }
  ++written_;
  if (!c.complete()) ++incomplete_;
  std::printf("capture %u (%s) at target tick %llu: %d samples (%d before the trigger), %d missing, %s\n",
              c.id, hardware::describe(c.cause), static_cast<unsigned long long>(c.trigger_tick),
              c.total_samples, c.pre_samples, c.total_samples - c.received_samples, qPrintable(path));
  std::fflush(stdout);
}

void CaptureRun::run_ended(int code) {
  run_over_ = true;
  run_code_ = code;
  since_end_.start();
  poll_.start(20);
}

void CaptureRun::poll() {
  const bool coming = triggered_ || announced_ > received_;
  const qint64 t = since_end_.elapsed();
  if ((!coming && t >= kGraceMs) || t >= kWaitMs) {
    if (coming)
      std::fprintf(stderr, "smc-link: a capture did not arrive within %d ms of the run's end\n", kWaitMs);
    finish(failed_ ? 1 : run_code_ != 0 ? run_code_ : written_ == 0 ? 4 : incomplete_ > 0 ? 3 : 0);
  }
}

void CaptureRun::finish(int code) {
  if (finished_) return;
  finished_ = true;
  poll_.stop();
  if (code == 4) std::fprintf(stderr, "smc-link: no capture: the trigger did not occur during the run\n");
  done_(code);
}

}  // namespace smc::app
