#include "ui/target_capture_box.h"

#include <QComboBox>
#include <QDateTime>
#include <QDir>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <limits>

#include "hardware/link_thread.h"
#include "ui/recording_source.h"
#include "ui/run_feed.h"

namespace smc::ui {

using hardware::LinkState;
using protocol::CaptureState;

namespace {

QString coloured(const QString& text, bool ok) {
  return QStringLiteral("<span style=\"color:%1\">%2</span>")
      .arg(ok ? QStringLiteral("#1a7f1a") : QStringLiteral("#b00000"), text.toHtmlEscaped());
}

}  // namespace

CaptureBox::CaptureBox(hardware::LinkThread& link, RunFeed& feed, std::function<model::Scenario()> scenario,
                       std::function<QString()> folder, QWidget* parent)
    : QGroupBox(tr("Capture (on the target, every tick)"), parent),
      link_(link),
      scenario_(std::move(scenario)),
      folder_(std::move(folder)),
      source_(new RecordingSource(this)) {
  setObjectName("targetCapture");
  feed.add_source(source_);
  auto* f = new QFormLayout(this);
  channel_ = new QComboBox(this);
  channel_->setObjectName("captureChannel");
  channel_->setToolTip(tr("The telemetry channel the trigger watches (the target's list, after Connect)"));
  level_ = new QDoubleSpinBox(this);
  level_->setObjectName("captureLevel");
  level_->setRange(-1e9, 1e9);
  level_->setDecimals(6);
  level_->setValue(0.5);
  level_->setToolTip(tr("Trigger level, in the channel's unit"));
  edge_ = new QComboBox(this);
  edge_->setObjectName("captureEdge");
  edge_->addItems({tr("rising"), tr("falling"), tr("either")});
  auto* row1 = new QHBoxLayout;
  row1->addWidget(channel_, 2);
  row1->addWidget(level_, 2);
  row1->addWidget(edge_, 1);
  f->addRow(tr("Trigger"), row1);
  pre_ = new QSpinBox(this);
  pre_->setObjectName("capturePre");
  pre_->setRange(0, 65534);
  pre_->setValue(100);
  pre_->setToolTip(tr("Ticks kept before the trigger sample"));
  post_ = new QSpinBox(this);
  post_->setObjectName("capturePost");
  post_->setRange(1, 65535);
  post_->setValue(400);
  post_->setToolTip(tr("Ticks from the trigger sample on; pre + post at most the target's buffer"));
  mode_ = new QComboBox(this);
  mode_->setObjectName("captureMode");
  mode_->addItems({tr("single"), tr("normal"), tr("auto")});
  mode_->setToolTip(
      tr("single: one capture; normal: re-armed after each; auto: as normal, and a capture after 1 s "
         "without a trigger"));
  auto* row2 = new QHBoxLayout;
  row2->addWidget(new QLabel(tr("pre"), this));
  row2->addWidget(pre_, 1);
  row2->addWidget(new QLabel(tr("post"), this));
  row2->addWidget(post_, 1);
  row2->addWidget(mode_, 1);
  f->addRow(tr("Samples"), row2);
  arm_ = new QPushButton(tr("Arm"), this);
  arm_->setObjectName("captureArm");
  force_ = new QPushButton(tr("Force"), this);
  force_->setObjectName("captureForce");
  force_->setToolTip(tr("Trigger at the next tick, whatever the level"));
  disarm_ = new QPushButton(tr("Disarm"), this);
  disarm_->setObjectName("captureDisarm");
  auto* row3 = new QHBoxLayout;
  row3->addWidget(arm_);
  row3->addWidget(force_);
  row3->addWidget(disarm_);
  f->addRow(row3);
  status_ = new QLabel(tr("idle"), this);
  status_->setObjectName("captureStatus");
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  f->addRow(tr("Status"), status_);

  const hardware::TargetLink* l = link_.link();
  connect(l, &hardware::TargetLink::handshake_done, this,
          [this](const hardware::TargetInfo& info, const QVector<hardware::ChannelInfo>& channels) {
            info_ = info;
            channels_ = channels;
            const QString was = channel_->currentText();
            channel_->clear();
            for (const auto& c : channels) channel_->addItem(c.name);
            const int i = channel_->findText(was.isEmpty() ? QStringLiteral("theta_ref") : was);
            if (i >= 0) channel_->setCurrentIndex(i);
            update_buttons();
          });
  connect(l, &hardware::TargetLink::state_changed, this, [this](LinkState s, const QString&) {
    state_ = s;
    if (s == LinkState::disconnected) capture_state_ = CaptureState::idle;
    update_buttons();
  });
  connect(l, &hardware::TargetLink::capture_status, this, &CaptureBox::on_status);
  connect(l, &hardware::TargetLink::capture_received, this, &CaptureBox::on_capture);
  connect(l, &hardware::TargetLink::capture_failed, this,
          [this](const QString& why) { show_text(why, false); });
  connect(arm_, &QPushButton::clicked, this, &CaptureBox::arm);
  connect(force_, &QPushButton::clicked, this, &CaptureBox::force);
  connect(disarm_, &QPushButton::clicked, this, &CaptureBox::disarm);
  update_buttons();
}

bool CaptureBox::arm() {
  if (state_ != LinkState::ready && state_ != LinkState::running && state_ != LinkState::faulted) {
    show_text(tr("Cannot arm: the link is %1").arg(QString::fromUtf8(hardware::describe(state_))), false);
    return false;
  }
  hardware::CaptureRequest r;
  r.channel = channel_->currentText();
  r.level = level_->value();
  r.edge = static_cast<protocol::CaptureEdge>(edge_->currentIndex());
  r.mode = static_cast<protocol::CaptureMode>(mode_->currentIndex());
  r.pre_samples = pre_->value();
  r.post_samples = post_->value();
  r.auto_ticks =
      info_.tick_Hz > 0 ? info_.tick_Hz : 5000;  // auto: a capture after a second without a trigger
  QVector<QString> names;
  for (const auto& c : channels_) names.push_back(c.name);
  if (const QString bad = hardware::check_capture_request(r, names, 0); !bad.isEmpty()) {
    show_text(tr("Cannot arm: %1").arg(bad), false);
    return false;
  }
  show_text(tr("arming..."), true);
  link_.call([r](hardware::TargetLink& t) { t.arm_capture(r); });
  return true;
}

void CaptureBox::force() {
  link_.call([](hardware::TargetLink& t) { t.capture_command(protocol::CaptureAction::force); });
}

void CaptureBox::disarm() {
  link_.call([](hardware::TargetLink& t) { t.capture_command(protocol::CaptureAction::disarm); });
}

void CaptureBox::on_status(const protocol::CaptureStatus& st) {
  if (st.result != protocol::CommandResult::ok) return;  // capture_failed says why
  capture_state_ = st.state;
  QString text = QString::fromUtf8(protocol::describe(st.state));
  if (st.state == CaptureState::transferring)
    text += tr(" (%1 of %2 samples)").arg(st.sent_samples).arg(st.pre_samples + st.post_samples);
  if (st.capture > 0)
    text += tr("; capture %1 at tick %2 (%3)")
                .arg(st.capture)
                .arg(st.trigger_tick)
                .arg(QString::fromUtf8(hardware::describe(st.cause)));
  text += tr("; buffer %1 samples").arg(st.capacity_samples);
  show_text(text, true);
  update_buttons();
}

void CaptureBox::on_capture(const hardware::CaptureResult& c) {
  const QString dir = folder_();
  if (!QDir().mkpath(dir)) {
    show_text(tr("capture %1 not written: cannot create '%2'").arg(c.id).arg(dir), false);
    return;
  }
  const QString stamp = QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss-zzz"));
  const QString path = QDir(dir).filePath(QStringLiteral("capture-%1-%2.csv").arg(stamp).arg(c.id));
  if (const QString err = hardware::write_capture_csv(path, c, channels_, info_); !err.isEmpty()) {
    show_text(err, false);
    return;
  }
  if (const QString err = source_->open(path, scenario_()); !err.isEmpty()) {
    show_text(err, false);
    return;
  }
  last_file_ = path;
  ++shown_;
  const int missing = c.total_samples - c.received_samples;
  show_text(tr("capture %1: %2 samples (%3 before the trigger)%4; shown as a run, file %5")
                .arg(c.id)
                .arg(c.total_samples)
                .arg(c.pre_samples)
                .arg(missing > 0 ? tr(", %1 missing").arg(missing) : QString())
                .arg(path),
            missing == 0);
  emit captureShown(path);
}

void CaptureBox::show_text(const QString& text, bool ok) {
  status_->setText(coloured(text, ok));
  status_->setToolTip(text);
  if (!ok) emit message(tr("Capture: %1").arg(text), 10000);
}

void CaptureBox::update_buttons() {
  const bool up = state_ == LinkState::ready || state_ == LinkState::running || state_ == LinkState::faulted;
  arm_->setEnabled(up && channel_->count() > 0);
  force_->setEnabled(up && capture_state_ == CaptureState::armed);
  disarm_->setEnabled(up && capture_state_ != CaptureState::idle);
}

}  // namespace smc::ui
