#include "hardware/ident_session.h"

#include <QDir>
#include <nlohmann/json.hpp>

#include "io/file.h"

namespace smc::hardware {

IdentSession::IdentSession(TargetLink& link, QObject* parent) : QObject(parent), link_(link) {
  connect(&link_, &TargetLink::upload_finished, this, &IdentSession::on_upload);
  connect(&link_, &TargetLink::run_finished, this, &IdentSession::on_run_finished);
  connect(&link_, &TargetLink::command_failed, this, &IdentSession::on_command_failed);
  connect(&link_, &TargetLink::state_changed, this, &IdentSession::on_state);
}

IdentSession::~IdentSession() = default;

void IdentSession::start(const IdentPlan& plan) {
  if (phase_ != Phase::idle) {
    emit failed(QStringLiteral("an identification is already under way"), results_);
    return;
  }
  results_.clear();
  cancelled_ = false;
  index_ = -1;
  plan_ = plan;
  if (plan_.tests.isEmpty()) {
    emit failed(QStringLiteral("no identification test chosen"), results_);
    return;
  }
  if (link_.state() != LinkState::ready) {
    emit failed(QStringLiteral("cannot run the identification tests: the link is %1")
                    .arg(QString::fromUtf8(describe(link_.state()))),
                results_);
    return;
  }
  if (!QDir().mkpath(plan_.out_dir)) {
    emit failed(QStringLiteral("cannot create %1").arg(plan_.out_dir), results_);
    return;
  }
  phase_ = Phase::common;
  link_.apply_params(plan_.common);
}

void IdentSession::cancel() {
  if (phase_ == Phase::idle) return;
  cancelled_ = true;
  // A run stops at once (run_finished follows, with the recording so far); an upload under way ends
  // first (on_upload then ends the sequence), so nothing is left half-written.
  if (phase_ == Phase::running) link_.stop_run();
}

void IdentSession::on_upload(const UploadResult& r) {
  if (phase_ != Phase::common && phase_ != Phase::test_params) return;
  if (cancelled_) return fail(QStringLiteral("cancelled"));
  if (!r.ok) {
    const QString what = phase_ == Phase::common
                             ? QStringLiteral("the gains and drive parameters")
                             : QStringLiteral("test %1's parameters").arg(plan_.tests[index_].name);
    return fail(QStringLiteral("writing %1 failed: %2").arg(what, r.message));
  }
  if (phase_ == Phase::common) return next_test();
  start_test_run();
}

void IdentSession::next_test() {
  ++index_;
  if (index_ >= plan_.tests.size()) {
    phase_ = Phase::idle;
    emit finished(results_);
    return;
  }
  const IdentTestPlan& t = plan_.tests[index_];
  emit test_started(index_, static_cast<int>(plan_.tests.size()), t.name);
  phase_ = Phase::test_params;
  link_.apply_params(t.params);
}

void IdentSession::start_test_run() {
  const IdentTestPlan& t = plan_.tests[index_];
  const QString dir = QDir(plan_.out_dir).filePath(t.name);
  if (!QDir().mkpath(dir)) return fail(QStringLiteral("test %1: cannot create %2").arg(t.name, dir));
  RunRequest req = t.run;
  req.decimation = 1;      // the loop rate: the fit replays every position tick
  req.duration_ticks = 0;  // the target's drive ends the test itself
  req.recording_path = QDir(dir).filePath(QStringLiteral("recording.csv"));
  phase_ = Phase::running;
  link_.start_run(req);
}

void IdentSession::on_command_failed(const QString& why) {
  if (phase_ != Phase::running) return;
  fail(QStringLiteral("test %1 did not start: %2").arg(plan_.tests[index_].name, why));
}

void IdentSession::on_run_finished(const RunSummary& s) {
  if (phase_ != Phase::running) return;
  const IdentTestPlan& t = plan_.tests[index_];
  IdentTestResult r{t.name, QDir(plan_.out_dir).filePath(t.name), s};
  results_.push_back(r);
  const QString json_error = write_run_json(t, s);
  if (cancelled_)
    return fail(QStringLiteral("cancelled during test %1 (%2 samples kept in %3)")
                    .arg(t.name)
                    .arg(s.samples)
                    .arg(s.recording_path));
  if (!s.recording_error.isEmpty())
    return fail(QStringLiteral("test %1: the recording failed: %2").arg(t.name, s.recording_error));
  if (!json_error.isEmpty()) return fail(QStringLiteral("test %1: %2").arg(t.name, json_error));
  if (!s.complete()) {
    const QString missing =
        s.end_confirmed
            ? QStringLiteral("%1 of %2 samples missing").arg(s.samples_missing).arg(s.samples_expected)
            : QStringLiteral("the end not confirmed by the target");
    return fail(QStringLiteral("test %1 ended %2 (%3; %4 samples kept in %5)")
                    .arg(t.name, s.end, missing)
                    .arg(s.samples)
                    .arg(s.recording_path));
  }
  emit test_finished(index_, r);
  next_test();
}

void IdentSession::on_state(LinkState s, const QString& why) {
  // A loss during a run arrives as run_finished ("link lost: ..."); between runs only as this.
  if (s != LinkState::disconnected || phase_ == Phase::idle || phase_ == Phase::running) return;
  fail(QStringLiteral("link lost: %1").arg(why));
}

QString IdentSession::write_run_json(const IdentTestPlan& t, const RunSummary& s) const {
  nlohmann::ordered_json doc = nlohmann::ordered_json::parse(t.run_json.toStdString(), nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) doc = nlohmann::ordered_json::object();
  nlohmann::ordered_json link;
  link["end"] = s.end.toStdString();
  link["complete"] = s.complete();
  link["end_confirmed"] = s.end_confirmed;
  link["samples_received"] = s.samples;
  if (s.end_confirmed) {
    link["samples_expected"] = s.samples_expected;
    link["samples_missing"] = s.samples_missing;
  }
  link["frames_lost"] = s.lost_frames;
  link["first_tick"] = s.first_tick;
  link["decimation"] = s.decimation;
  link["tick_Hz"] = s.tick_Hz;
  link["firmware"] = link_.target().firmware_id.toStdString();
  link["recording"] = "recording.csv";
  doc["link"] = link;
  const std::string path =
      QDir(QDir(plan_.out_dir).filePath(t.name)).filePath(QStringLiteral("run.json")).toStdString();
  return QString::fromStdString(io::write_file_atomic(path, doc.dump(4) + "\n"));
}

void IdentSession::fail(const QString& message) {
  phase_ = Phase::idle;
  emit failed(message, results_);
}

}  // namespace smc::hardware
