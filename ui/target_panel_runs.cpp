// The Target panel's runs on the target: a hardware run of the scenario (started, stopped, its end
// and messages; its bookkeeping is TargetRunSource's), where runs are recorded, and the Identify
// dock's identification over this link with the upload of identified estimates. The panel's widgets,
// connection and uploads are in target_panel.cpp.
#include <QCheckBox>
#include <QDateTime>
#include <QDir>
#include <QSpinBox>
#include <QStandardPaths>
#include <cmath>

#include "hardware/ident_plan/ident_plan.h"
#include "hardware/link_thread.h"
#include "ui/run_feed.h"
#include "ui/scenario_panel.h"
#include "ui/target_ident_source.h"
#include "ui/target_panel.h"
#include "ui/target_run_source.h"

namespace smc::ui {

using hardware::LinkState;

bool TargetPanel::start_hardware_run() {
  QString why;
  const model::Scenario s = scenario_->scenario();
  if (state_ != LinkState::ready)
    why = tr("the link is %1").arg(QString::fromUtf8(hardware::describe(state_)));
  else if (hardware_run() >= 0 || start_pending_)
    why = tr("a hardware run is in progress");
  else if (!scenario_->valid())
    why = tr("the scenario is invalid: %1").arg(scenario_->errors().join("; "));
  else if (control::reference_kind(s.reference) == control::ReferenceKind::table)
    why = tr("a reference table cannot be sent to a target (the protocol carries reference parameters only)");
  else if (info_.tick_Hz == 0)
    why = tr("the target announced no tick rate");
  if (!why.isEmpty()) {
    show_run_message(tr("Cannot start: %1").arg(why), false);
    return false;
  }
  hardware::RunRequest req;
  req.controller = s.controller;
  req.reference = s.reference;
  req.decimation = static_cast<std::uint16_t>(decimation_->value());
  // The scenario's length (with its pre-roll) in target ticks: a real drive has no "end of scenario",
  // and the simulated run to compare with has exactly this length.
  req.duration_ticks = static_cast<std::uint32_t>(
      std::lround((s.sim.duration_s - model::start_time_s(s)) * static_cast<double>(info_.tick_Hz)));
  run_recording_.clear();
  if (record_->isChecked()) {
    const QString dir = recordings_dir();
    if (!QDir().mkpath(dir)) {
      show_run_message(tr("Cannot start: cannot create '%1'").arg(dir), false);
      return false;
    }
    const QString stamp = QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss-zzz"));
    run_recording_ = QDir(dir).filePath(stamp + QStringLiteral(".csv"));
    req.recording_path = run_recording_;
  }
  recording_label_->set_full_text(run_recording_.isEmpty() ? tr("(not recorded)") : run_recording_);
  source_->expect(s, decimation_->value());
  start_pending_ = true;
  update_buttons();
  show_run_message(tr("starting..."), true);
  link_->call([req](hardware::TargetLink& t) { t.start_run(req); });
  return true;
}

QString TargetPanel::recordings_dir() {
  // Generic data + one folder: AppDataLocation adds the organisation and the application name,
  // both "smc-workbench" (the doubled folder of legacy_recordings_dir()).
  return QDir(QStandardPaths::writableLocation(QStandardPaths::GenericDataLocation))
      .filePath(QStringLiteral("smc-workbench/recordings"));
}

QString TargetPanel::legacy_recordings_dir() {
  return QDir(QStandardPaths::writableLocation(QStandardPaths::AppDataLocation)).filePath("recordings");
}

QString TargetPanel::open_recording_dir() {
  const QDir fresh(recordings_dir()), legacy(legacy_recordings_dir());
  const auto csv = QStringList{QStringLiteral("*.csv")};
  if (fresh.entryList(csv, QDir::Files).isEmpty() && legacy.exists() &&
      !legacy.entryList(csv, QDir::Files).isEmpty())
    return legacy.path();  // recordings made before the move are where they were written
  return fresh.path();
}

void TargetPanel::stop_hardware_run() {
  link_->call([](hardware::TargetLink& t) { t.stop_run(); });
}

int TargetPanel::hardware_run() const {
  return feed_.run_of(source_);
}

void TargetPanel::on_run_started() {
  start_pending_ = false;
  show_run_message(tr("running on the target"), true);
  update_buttons();
}

void TargetPanel::on_run_finished(const hardware::RunSummary& summary) {
  start_pending_ = false;  // the run itself ended in source_ (connected first)
  QString text =
      tr("%1: %2 samples, %3 lost frames").arg(summary.end).arg(summary.samples).arg(summary.lost_frames);
  if (summary.samples_missing > 0)
    text += tr(", %1 of %2 samples missing").arg(summary.samples_missing).arg(summary.samples_expected);
  else if (!summary.end_confirmed)
    text += tr(" (not confirmed by the target: missing samples unknown)");
  if (!summary.recording_path.isEmpty())
    text += summary.recording_error.isEmpty() ? tr("; recorded to %1").arg(summary.recording_path)
                                              : tr("; recording failed: %1").arg(summary.recording_error);
  show_run_message(text, summary.complete() && summary.recording_error.isEmpty());
  update_buttons();
}

void TargetPanel::on_command_failed(const QString& why) {
  if (start_pending_) source_->fail_start(why);  // kept in the run list with the reason
  start_pending_ = false;
  show_run_message(why, false);
  update_buttons();
}

void TargetPanel::show_run_message(const QString& text, bool ok) {
  run_label_->setText(coloured(text, ok));
  emit message(tr("Hardware run: %1").arg(text), ok ? 5000 : 15000);
}

std::shared_ptr<IdentSource> TargetPanel::make_ident_source(QString& why_not) {
  why_not.clear();
  if (state_ != LinkState::ready)
    why_not = tr("the target is %1: connect it in the Target panel")
                  .arg(QString::fromUtf8(hardware::describe(state_)));
  else if (hardware_run() >= 0 || start_pending_)
    why_not = tr("a hardware run is under way on the target");
  else if (upload_busy_)
    why_not = tr("an upload to the target is under way");
  else if (identifying_)
    why_not = tr("an identification is already under way on the target");
  if (!why_not.isEmpty()) return nullptr;
  const QString stamp = QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd-HHmmss-zzz"));
  const QString dir = QDir(recordings_dir()).filePath(QStringLiteral("identify-") + stamp);
  identifying_ = true;
  update_buttons();
  show_run_message(tr("identification tests on the target, recorded to %1").arg(dir), true);
  recording_label_->set_full_text(dir);
  return std::make_shared<TargetIdentSource>(handle_, dir.toStdString(), [this, dir] {
    identifying_ = false;
    show_run_message(tr("identification tests ended (recordings in %1)").arg(dir), true);
    update_buttons();
  });
}

bool TargetPanel::upload_estimates(const model::Scenario& s, QString& why_not) {
  why_not.clear();
  if (state_ != LinkState::ready)
    why_not = tr("the target is %1").arg(QString::fromUtf8(hardware::describe(state_)));
  else if (upload_busy_ || identifying_ || hardware_run() >= 0 || start_pending_)
    why_not = tr("the target is busy (an upload, a run or an identification)");
  if (!why_not.isEmpty()) return false;
  const hardware::EstimateUpload up = hardware::estimate_assignments(s);
  estimates_message_ = tr("current loop derived on the target: Kp %1 V/A, Ki %2 V/(A s), slip gain %3 1/s")
                           .arg(static_cast<double>(up.derived.Kp_V_per_A), 0, 'g', 6)
                           .arg(static_cast<double>(up.derived.Ki_V_per_A_s), 0, 'g', 6)
                           .arg(static_cast<double>(up.derived.slip_gain_per_s), 0, 'g', 6);
  apply_params(up.values);
  return true;
}

}  // namespace smc::ui
