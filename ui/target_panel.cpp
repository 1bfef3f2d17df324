#include "ui/target_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFontDatabase>
#include <QFormLayout>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QVBoxLayout>
#include <cmath>
#include <utility>

#include "hardware/link_thread.h"
#include "hardware/transport.h"
#include "ui/run_feed.h"
#include "ui/scenario_panel.h"
#include "ui/target_capture_box.h"
#include "ui/target_ident_source.h"
#include "ui/target_run_source.h"
#include "ui/target_stats_view.h"
#include "ui/telemetry_samples.h"

namespace smc::ui {

using hardware::LinkState;

ElidedLabel::ElidedLabel(QWidget* parent) : QLabel(parent) {
  setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);  // any width: the text is elided
  setTextInteractionFlags(Qt::TextSelectableByMouse);
}

void ElidedLabel::set_full_text(const QString& text) {
  full_ = text;
  setToolTip(text);
  elide();
}

void ElidedLabel::resizeEvent(QResizeEvent* e) {
  QLabel::resizeEvent(e);
  elide();
}

void ElidedLabel::elide() {
  setText(fontMetrics().elidedText(full_, Qt::ElideMiddle, std::max(0, contentsRect().width())));
}

namespace {

constexpr int kMaxRecent = 8;
constexpr int kInspectorIntervalMs = 500;
// The driver's default (LinkOptions is the one place for it), measured to survive a loaded desktop.
const int kLinkTimeoutMs = hardware::LinkOptions{}.silence_timeout_ms;

QString rtt_text(double ms) {
  return ms < 0 ? QStringLiteral("-") : QString::number(ms, 'f', 2);
}

}  // namespace

QString TargetPanel::coloured(const QString& text, bool ok) {
  return QStringLiteral("<span style=\"color:%1\">%2</span>")
      .arg(ok ? QStringLiteral("#1a7f1a") : QStringLiteral("#b00000"), text.toHtmlEscaped());
}

TargetPanel::TargetPanel(ScenarioPanel* scenario, RunFeed& feed, bool use_settings, QWidget* parent)
    : QWidget(parent),
      scenario_(scenario),
      feed_(feed),
      use_settings_(use_settings),
      link_(std::make_unique<hardware::LinkThread>()),
      handle_(std::make_shared<TargetLinkHandle>(link_.get(), this)) {
  setObjectName("targetPanel");
  build_ui();

  // Every signal of the link comes from its thread: these connections are queued. The run source
  // connects first, so this panel's slots see the run list already updated.
  const hardware::TargetLink* l = link_->link();
  source_ = new TargetRunSource(
      l, [this] { link_->call([](hardware::TargetLink& t) { t.stop_run(); }); }, this);
  feed_.add_source(source_);
  connect(&feed_, &RunFeed::runBegun, this, [this](SampleSource* src, int id) {
    if (src == source_) emit hardwareRunStarted(id);
  });
  connect(&feed_, &RunFeed::samplesAdded, this,
          [this](SampleSource* src, int id, const std::vector<model::Sample>& batch) {
            if (src == source_) emit hardwareSamples(id, batch);
          });
  connect(&feed_, &RunFeed::runEnded, this, [this](SampleSource* src, int id, const RunEnd&) {
    if (src != source_) return;
    update_buttons();
    emit hardwareRunFinished(id);
  });
  connect(l, &hardware::TargetLink::state_changed, this, &TargetPanel::on_state);
  connect(l, &hardware::TargetLink::handshake_done, this, &TargetPanel::on_handshake);
  connect(l, &hardware::TargetLink::counters_changed, this, &TargetPanel::on_counters);
  connect(l, &hardware::TargetLink::upload_finished, this, &TargetPanel::on_upload);
  connect(l, &hardware::TargetLink::run_started, this, &TargetPanel::on_run_started);
  connect(l, &hardware::TargetLink::run_finished, this, &TargetPanel::on_run_finished);
  connect(l, &hardware::TargetLink::command_failed, this, &TargetPanel::on_command_failed);
  connect(l, &hardware::TargetLink::inspector_dump_ready, inspector_, &QPlainTextEdit::setPlainText);
  connect(l, &hardware::TargetLink::stats_received, stats_, &TargetStatsView::show_stats);
  connect(l, &hardware::TargetLink::stats_unavailable, stats_, &TargetStatsView::show_unavailable);

  inspector_timer_.setInterval(kInspectorIntervalMs);
  connect(&inspector_timer_, &QTimer::timeout, this, [this] {
    if (inspector_->isVisible()) refresh_inspector();  // a hidden dock costs nothing
  });
  inspector_timer_.start();
  // Deleting the run in progress (Delete, Clear) stops it on the target: RunFeed calls source_->stop().
  update_buttons();
}

TargetPanel::~TargetPanel() {
  // An identification's worker may still hold the handle: from here on it posts nothing.
  handle_->close();
  // Best effort: a STOP goes out before LinkThread's destructor closes the link. Should it not get
  // through, the target's heartbeat watchdog stops the drive.
  if (state_ == LinkState::running) link_->call([](hardware::TargetLink& t) { t.stop_run(); });
}

void TargetPanel::build_ui() {
  auto* top = new QVBoxLayout(this);

  auto* conn = new QGroupBox(tr("Connection"), this);
  auto* cf = new QFormLayout(conn);
  endpoint_ = new QComboBox(conn);
  endpoint_->setObjectName("targetEndpoint");
  endpoint_->setEditable(true);
  endpoint_->setInsertPolicy(QComboBox::NoInsert);
  endpoint_->setToolTip(
      tr("A serial port (/dev/ttyACM0, COM3, /dev/ttyUSB0@921600+rtscts) or a TCP "
         "host:port (localhost:5555, tcp://127.0.0.1:5555)"));
  endpoint_->lineEdit()->setPlaceholderText(tr("/dev/ttyACM0 or host:port"));
  endpoint_->addItems(hardware::available_serial_ports());
  QStringList recent;
  if (use_settings_) recent = QSettings().value("target/recent").toStringList();
  for (const QString& r : recent)
    if (endpoint_->findText(r) < 0) endpoint_->addItem(r);
  if (!recent.isEmpty()) endpoint_->setCurrentText(recent.front());
  cf->addRow(tr("Endpoint"), endpoint_);
  endpoint_error_ = new QLabel(conn);
  endpoint_error_->setObjectName("targetEndpointError");
  endpoint_error_->setWordWrap(true);
  cf->addRow(QString(), endpoint_error_);
  baud_ = new QComboBox(conn);
  baud_->setObjectName("targetBaud");
  baud_->setEditable(true);
  for (int b : {115200, 230400, 460800, 921600, 1000000, 2000000, 3000000})
    baud_->addItem(QString::number(b));
  baud_->setCurrentText(use_settings_ ? QSettings().value("target/baud", "921600").toString()
                                      : QStringLiteral("921600"));
  baud_->setToolTip(tr("Serial ports only; a baud rate in the endpoint (\"@115200\") takes precedence"));
  auto* baud_row = new QHBoxLayout;
  baud_row->addWidget(baud_, 1);
  auto_reconnect_ = new QCheckBox(tr("Reconnect automatically"), conn);
  auto_reconnect_->setObjectName("targetAutoReconnect");
  auto_reconnect_->setToolTip(
      tr("After a lost link, reconnect with a backoff of 100 ms doubling to 2 s "
         "(applies from the next Connect)"));
  auto_reconnect_->setText(tr("Reconnect"));
  baud_row->addWidget(auto_reconnect_);
  cf->addRow(tr("Baud"), baud_row);
  silence_ = new QSpinBox(conn);
  silence_->setObjectName("targetLinkTimeout");
  silence_->setRange(60, 60000);
  silence_->setSuffix(QStringLiteral(" ms"));
  // Longer than the driver's 60 ms: a desktop under load can leave a thread unscheduled for a few
  // hundred ms, and a false "link lost" ends a run; the target's own 200 ms heartbeat watchdog,
  // not this timeout, is what stops the drive when the host really goes away.
  silence_->setValue(use_settings_ ? QSettings().value("target/link_timeout_ms", kLinkTimeoutMs).toInt()
                                   : kLinkTimeoutMs);
  silence_->setToolTip(tr("No byte from the target for this long means the link is lost (default %1 ms, "
                          "the driver's, measured on a loaded desktop; applies from the next Connect)")
                           .arg(kLinkTimeoutMs));
  cf->addRow(tr("Link timeout"), silence_);
  key_file_ = new QLineEdit(conn);
  key_file_->setObjectName("targetKeyFile");
  key_file_->setPlaceholderText(tr("none (no authentication)"));
  key_file_->setToolTip(
      tr("Pre-shared key file for the target's authentication (64 to 128 hex digits, mode 0600, as "
         "smc-target --key-file); applies from the next Connect"));
  if (use_settings_) key_file_->setText(QSettings().value("target/key_file").toString());
  cf->addRow(tr("Key file"), key_file_);
  auto* cb = new QHBoxLayout;
  connect_ = new QPushButton(tr("Connect"), conn);
  connect_->setObjectName("targetConnect");
  disconnect_ = new QPushButton(tr("Disconnect"), conn);
  disconnect_->setObjectName("targetDisconnect");
  cb->addWidget(connect_);
  cb->addWidget(disconnect_);
  cf->addRow(cb);
  state_label_ = new QLabel(conn);
  state_label_->setObjectName("targetState");
  state_label_->setWordWrap(true);
  state_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  cf->addRow(tr("State"), state_label_);
  identity_ = new QLabel(tr("-"), conn);
  identity_->setObjectName("targetIdentity");
  identity_->setWordWrap(true);
  cf->addRow(tr("Target"), identity_);
  top->addWidget(conn);

  auto* cnt = new QGroupBox(tr("Counters"), this);
  auto* cg = new QGridLayout(cnt);
  const std::pair<const char*, QString> counters[] = {{"bytes_rx", tr("bytes rx")},
                                                      {"bytes_tx", tr("bytes tx")},
                                                      {"frames", tr("frames")},
                                                      {"samples", tr("samples")},
                                                      {"crc_errors", tr("CRC errors")},
                                                      {"length_errors", tr("length errors")},
                                                      {"resyncs", tr("resyncs")},
                                                      {"lost_frames", tr("lost frames")},
                                                      {"sequence_gaps", tr("sequence gaps")},
                                                      {"retransmits", tr("retransmits")},
                                                      {"rtt", tr("RTT last [ms]")},
                                                      {"rtt_max", tr("RTT max [ms]")}};
  int k = 0;
  for (const auto& [key, label] : counters) {
    auto* v = new QLabel(QStringLiteral("0"), cnt);
    v->setObjectName(QStringLiteral("counter:%1").arg(QLatin1String(key)));
    v->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
    cg->addWidget(new QLabel(label, cnt), k / 2, (k % 2) * 2);
    cg->addWidget(v, k / 2, (k % 2) * 2 + 1);
    counter_labels_.emplace_back(QLatin1String(key), v);
    ++k;
  }

  stats_ = new TargetStatsView(this);

  auto* run = new QGroupBox(tr("Hardware run"), this);
  auto* rf = new QFormLayout(run);
  decimation_ = new QSpinBox(run);
  decimation_->setObjectName("targetDecimation");
  decimation_->setRange(1, 1000);
  decimation_->setValue(1);
  decimation_->setToolTip(tr("Send every N-th control tick (a slow link: fewer samples per second)"));
  rf->addRow(tr("Decimation"), decimation_);
  record_ = new QCheckBox(tr("Record to CSV"), run);
  record_->setObjectName("targetRecord");
  record_->setChecked(true);
  rf->addRow(record_);
  recording_label_ = new ElidedLabel(run);
  recording_label_->setObjectName("targetRecording");
  rf->addRow(tr("File"), recording_label_);
  auto* rb = new QHBoxLayout;
  start_ = new QPushButton(tr("Start hardware run"), run);
  start_->setObjectName("targetStart");
  stop_ = new QPushButton(tr("Stop"), run);
  stop_->setObjectName("targetStop");
  rb->addWidget(start_);
  rb->addWidget(stop_);
  rf->addRow(rb);
  run_label_ = new QLabel(run);
  run_label_->setObjectName("targetRunMessage");
  run_label_->setWordWrap(true);
  rf->addRow(run_label_);
  top->addWidget(run);
  capture_ = new CaptureBox(
      *link_, feed_, [this] { return scenario_->scenario(); }, &TargetPanel::recordings_dir, this);
  connect(capture_, &CaptureBox::message, this, &TargetPanel::message);
  top->addWidget(capture_);
  auto* par = new QGroupBox(tr("Parameters"), this);
  auto* pv = new QVBoxLayout(par);
  with_drive_ = new QCheckBox(tr("Include drive parameters"), par);
  with_drive_->setObjectName("targetWithDrive");
  with_drive_->setToolTip(
      tr("Also write the scenario's drive parameters (current loop, limits); a target "
         "refuses those it fixes (e.g. its loop rates) and the upload is rolled back"));
  apply_ = new QPushButton(tr("Apply gains to target"), par);
  apply_->setObjectName("targetApply");
  apply_->setToolTip(
      tr("Write the scenario's controller gains to the target and read each one back; on a "
         "refusal the values already written are restored"));
  upload_label_ = new QLabel(par);
  upload_label_->setObjectName("targetUploadResult");
  upload_label_->setWordWrap(true);
  upload_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  pv->addWidget(with_drive_);
  pv->addWidget(apply_);
  pv->addWidget(upload_label_);
  top->addWidget(par);
  // What a run needs (connection, the run, gains) above the fold; the diagnostics below.
  top->addWidget(cnt);
  top->addWidget(stats_);

  auto* raw = new QGroupBox(tr("Raw bytes (newest last)"), this);
  auto* rv = new QVBoxLayout(raw);
  inspector_ = new QPlainTextEdit(raw);
  inspector_->setObjectName("targetInspector");
  inspector_->setReadOnly(true);
  inspector_->setLineWrapMode(QPlainTextEdit::NoWrap);
  inspector_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  inspector_->setMinimumHeight(160);
  refresh_ = new QPushButton(tr("Refresh"), raw);
  refresh_->setObjectName("targetInspectorRefresh");
  rv->addWidget(inspector_);
  rv->addWidget(refresh_);
  top->addWidget(raw, 1);

  connect(endpoint_, &QComboBox::editTextChanged, this, &TargetPanel::on_endpoint_edited);
  connect(endpoint_->lineEdit(), &QLineEdit::returnPressed, this, &TargetPanel::connect_target);
  connect(connect_, &QPushButton::clicked, this, &TargetPanel::connect_target);
  connect(disconnect_, &QPushButton::clicked, this, &TargetPanel::disconnect_target);
  connect(apply_, &QPushButton::clicked, this, &TargetPanel::apply_gains);
  connect(start_, &QPushButton::clicked, this, &TargetPanel::start_hardware_run);
  connect(stop_, &QPushButton::clicked, this, &TargetPanel::stop_hardware_run);
  connect(refresh_, &QPushButton::clicked, this, &TargetPanel::refresh_inspector);
  on_endpoint_edited(endpoint_->currentText());
  on_state(LinkState::disconnected, {});
}

QLabel* TargetPanel::counterLabel(const QString& key) const {
  for (const auto& [k, l] : counter_labels_)
    if (k == key) return l;
  return nullptr;
}

void TargetPanel::on_endpoint_edited(const QString& text) {
  hardware::LinkEndpoint ep;
  QString error;
  if (text.trimmed().isEmpty()) {
    endpoint_error_->setText(tr("Enter a serial port or host:port"));
    baud_->setEnabled(true);
    return;
  }
  if (!hardware::parse_endpoint(text.trimmed(), ep, error)) {
    endpoint_error_->setText(coloured(error, false));
    return;
  }
  const bool serial = ep.kind == hardware::LinkEndpoint::Kind::serial;
  baud_->setEnabled(serial && !text.contains('@'));
  endpoint_error_->setText(serial ? tr("serial port %1").arg(ep.port_name)
                                  : tr("TCP %1:%2").arg(ep.host).arg(ep.tcp_port));
}

bool TargetPanel::connect_target() {
  const QString text = endpoint_->currentText().trimmed();
  hardware::LinkEndpoint ep;
  QString error;
  if (state_ != LinkState::disconnected)
    error = tr("already connected: disconnect first");
  else if (text.isEmpty())
    error = tr("no endpoint: enter a serial port or host:port");
  else if (!hardware::parse_endpoint(text, ep, error))
    error = tr("'%1': %2").arg(text, error);
  if (error.isEmpty() && ep.kind == hardware::LinkEndpoint::Kind::serial && !text.contains('@')) {
    bool ok = false;
    const int baud = baud_->currentText().toInt(&ok);
    if (!ok || baud <= 0) error = tr("baud rate '%1' is not a positive number").arg(baud_->currentText());
    ep.baud = baud;
  }
  if (!error.isEmpty()) {
    endpoint_error_->setText(coloured(error, false));
    emit message(tr("Target: %1").arg(error), 10000);
    return false;
  }
  if (use_settings_) {
    QSettings st;
    st.setValue("target/baud", baud_->currentText());
    st.setValue("target/link_timeout_ms", silence_->value());
    st.setValue("target/key_file", key_file_->text().trimmed());
  }
  hardware::LinkOptions o;
  o.auto_reconnect = auto_reconnect_->isChecked();
  o.silence_timeout_ms = silence_->value();
  o.key_file = key_file_->text().trimmed();
  connected_text_ = text;
  info_ = {};
  identity_->setText(tr("-"));
  link_->call([ep, o](hardware::TargetLink& t) { t.connect_to(ep, o); });
  emit message(tr("Target: connecting to %1").arg(ep.to_string()), 5000);
  return true;
}

void TargetPanel::disconnect_target() {
  connected_text_.clear();
  link_->call([](hardware::TargetLink& t) { t.disconnect_from(); });
}

void TargetPanel::on_state(LinkState s, const QString& reason) {
  const LinkState before = state_;
  state_ = s;
  reason_ = reason;
  const bool bad = s == LinkState::disconnected || s == LinkState::faulted;
  QString text = QStringLiteral("<b>%1</b>").arg(QString::fromUtf8(hardware::describe(s)));
  if (!reason.isEmpty()) text += QStringLiteral(": ") + coloured(reason, !bad);
  state_label_->setText(text);
  // Kept after a lost link (what the target did last), but greyed: it is no longer current.
  stats_->setEnabled(s == LinkState::ready || s == LinkState::running || s == LinkState::faulted);
  if (s == LinkState::ready && before == LinkState::handshaking && !connected_text_.isEmpty())
    remember_endpoint(connected_text_);  // only endpoints that reached a target go to the list
  if (s == LinkState::faulted)
    stop_->setText(tr("Acknowledge fault"));
  else
    stop_->setText(tr("Stop"));
  if (start_pending_ && (s == LinkState::disconnected || s == LinkState::faulted))
    source_->fail_start(reason.isEmpty() ? QString::fromUtf8(hardware::describe(s)) : reason);
  if (s != LinkState::ready) start_pending_ = false;
  if (s == LinkState::disconnected || s == LinkState::connecting) upload_busy_ = false;
  if (!reason.isEmpty() && (bad || s == LinkState::ready))
    emit message(tr("Target %1: %2").arg(QString::fromUtf8(hardware::describe(s)), reason), 10000);
  update_buttons();
  emit stateChanged(s, reason);
}

void TargetPanel::remember_endpoint(const QString& text) {
  if (endpoint_->findText(text) < 0) endpoint_->addItem(text);
  if (!use_settings_) return;
  QSettings st;
  QStringList recent = st.value("target/recent").toStringList();
  recent.removeAll(text);
  recent.prepend(text);
  while (recent.size() > kMaxRecent) recent.removeLast();
  st.setValue("target/recent", recent);
}

void TargetPanel::on_handshake(const hardware::TargetInfo& info,
                               const QVector<hardware::ChannelInfo>& channels) {
  info_ = info;
  stats_->clear();  // a new connection: the last target's profile no longer applies
  const ChannelMapping& mapping = source_->mapping();  // set by source_, whose slot runs first
  identity_->setText(tr("%1, %2 Hz tick, %3 channels (%4 plotted)")
                         .arg(info.firmware_id.toHtmlEscaped())
                         .arg(info.tick_Hz)
                         .arg(channels.size())
                         .arg(mapping.mapped()));
  QStringList tip;
  for (const auto& c : channels) tip << QStringLiteral("%1 [%2] x %3").arg(c.name, c.unit).arg(c.scale);
  if (!mapping.ignored.isEmpty()) tip << QString() << tr("Not plotted:") << mapping.ignored;
  identity_->setToolTip(tip.join('\n'));
}

void TargetPanel::on_counters(const hardware::LinkCounters& c) {
  counters_ = c;
  const std::pair<const char*, QString> values[] = {{"bytes_rx", QString::number(c.bytes_rx)},
                                                    {"bytes_tx", QString::number(c.bytes_tx)},
                                                    {"frames", QString::number(c.frames)},
                                                    {"samples", QString::number(c.samples)},
                                                    {"crc_errors", QString::number(c.crc_errors)},
                                                    {"length_errors", QString::number(c.length_errors)},
                                                    {"resyncs", QString::number(c.resyncs)},
                                                    {"lost_frames", QString::number(c.lost_frames)},
                                                    {"sequence_gaps", QString::number(c.sequence_gaps)},
                                                    {"retransmits", QString::number(c.retransmits)},
                                                    {"rtt", rtt_text(c.rtt_ms)},
                                                    {"rtt_max", rtt_text(c.rtt_max_ms)}};
  for (const auto& [key, v] : values)
    if (QLabel* l = counterLabel(QLatin1String(key))) l->setText(v);
}

void TargetPanel::refresh_inspector() {
  link_->call([](hardware::TargetLink& t) { t.request_inspector_dump(); });
}

void TargetPanel::apply_gains() {
  if (!scenario_->valid()) {
    hardware::UploadResult r;
    r.message = tr("the scenario is invalid, nothing sent: %1").arg(scenario_->errors().join("; "));
    on_upload(r);
    return;
  }
  const model::Scenario s = scenario_->scenario();
  protocol::ParamSet set;
  set.gains = s.gains;
  set.drive = model::effective_drive(s);  // the estimates the scenario's own drive uses
  set.reference = s.reference;
  set.excite = s.excite;  // off unless the scenario excites: switches an earlier excitation off
  apply_params(hardware::param_assignments(set, true, with_drive_->isChecked(), false, true));
}

void TargetPanel::apply_params(const QVector<hardware::ParamAssignment>& values, bool validate_locally) {
  upload_busy_ = true;
  update_buttons();
  upload_label_->setText(tr("writing %1 values...").arg(values.size()));
  link_->call(
      [values, validate_locally](hardware::TargetLink& t) { t.apply_params(values, validate_locally); });
}

void TargetPanel::on_upload(const hardware::UploadResult& r) {
  if (identifying_) return;  // the identification's own writes (IdentSession reports them)
  upload_busy_ = false;
  last_upload_ = r;
  QString text = r.message;
  if (!r.ok && r.rolled_back) text += tr(" - rolled back, the target holds its previous values");
  const QString estimates = std::exchange(estimates_message_, {});
  if (r.ok && !estimates.isEmpty()) text += QStringLiteral("; ") + estimates;
  upload_label_->setText(coloured(text, r.ok));
  emit message(
      tr("%1: %2").arg(estimates.isEmpty() ? tr("Apply gains to target") : tr("Upload estimates"), text),
      r.ok ? 5000 : 15000);
  update_buttons();
  if (!estimates.isEmpty()) emit estimatesUploaded(r.ok, text);
  emit uploadFinished(r);
}

void TargetPanel::update_buttons() {
  const bool down = state_ == LinkState::disconnected;
  connect_->setEnabled(down);
  disconnect_->setEnabled(!down);
  endpoint_->setEnabled(down);
  apply_->setEnabled(!upload_busy_ && !identifying_ &&
                     (state_ == LinkState::ready || state_ == LinkState::running));
  start_->setEnabled(state_ == LinkState::ready && !start_pending_ && hardware_run() < 0 && !upload_busy_ &&
                     !identifying_);
  stop_->setEnabled(!identifying_ && (state_ == LinkState::running || state_ == LinkState::faulted));
  // The Identify dock's target source: a connected link with no hardware run of this panel.
  const bool ident = identifying_ || ((state_ == LinkState::ready || state_ == LinkState::running) &&
                                      !start_pending_ && hardware_run() < 0);
  if (ident != ident_available_) {
    ident_available_ = ident;
    emit identAvailabilityChanged(
        ident, ident ? tr("The identification tests on the connected target (%1)")
                           .arg(info_.firmware_id.isEmpty() ? connected_text_ : info_.firmware_id)
                     : tr("No target: connect one in the Target panel (and "
                          "no hardware run under way)."));
  }
}

}  // namespace smc::ui
