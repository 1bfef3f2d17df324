#pragma once
// The identification tests on a connected target, one after the other (issue 11): the host-side
// sequencing of `smc-link identify` and of the workbench's Identify dock.
//
// Inputs: a TargetLink in state ready, and an IdentPlan - the parameters every test needs (the
//   controller gains, whose PPI speed loop the no_load test uses, and the drive with the estimates
//   the host's scenario gives it), and per test its name, the ident.* rows (ident.test set), the
//   controller and reference of its run, and the run.json text the host knows for it (the scenario:
//   `smc-sim identify DIR` fits the folder with it).
// Outputs: per test DIR/<name>/recording.csv (the target's telemetry at the loop rate, decimation 1,
//   TargetLink's crash-safe recorder) and DIR/<name>/run.json (the plan's text with "link": the run's
//   end and sample accounting); the signals below.
// Sequence: common parameters written with read-back (all or nothing) -> for each test: its ident.*
//   rows written with read-back, the run started (SELECT_CONTROLLER, SET_REFERENCE, START_RUN; the
//   target's drive runs the test and ends the run itself) and recorded, run.json written ->
//   finished(). The target clears ident.test when a run takes it (docs/protocol.md), so its next run
//   is a normal one whatever happens here. A refused write, a run that faults, loses the link or
//   misses samples, or cancel() stops the sequence: failed() says which test and why; the recordings
//   made so far stay on disk (the failed test's too, with its run.json).
// Threading: create it in the TargetLink's thread (LinkThread's worker, or the main thread of a
//   command-line tool) and call start()/cancel() there or queued; its signals are then queued to
//   other threads (the dock's UI thread). Nothing blocks: every step waits for a TargetLink signal.
#include <QObject>
#include <QString>
#include <QVector>

#include "hardware/target_link.h"

namespace smc::hardware {

struct IdentTestPlan {
  QString name;                     ///< "dc", "ac", "no_load", "coast": the folder's name too
  QVector<ParamAssignment> params;  ///< written before its run (the ident.* rows, ident.test set)
  RunRequest run;                   ///< controller and reference; recording_path is set by the session
  QByteArray run_json;              ///< a JSON object, e.g. {"scenario": {...}}: DIR/<name>/run.json
};

struct IdentPlan {
  QString out_dir;
  QVector<ParamAssignment> common;  ///< written once, before the first test (gains, drive)
  QVector<IdentTestPlan> tests;
};

struct IdentTestResult {
  QString name;
  QString dir;         ///< DIR/<name>
  RunSummary summary;  ///< the run's end and accounting (recording_path: DIR/<name>/recording.csv)
};

class IdentSession : public QObject {
  Q_OBJECT
 public:
  explicit IdentSession(TargetLink& link, QObject* parent = nullptr);
  ~IdentSession() override;

  bool busy() const { return phase_ != Phase::idle; }
  const QVector<IdentTestResult>& results() const { return results_; }

 public slots:
  /// Runs the plan (the link must be ready and no sequence under way, else failed() at once).
  void start(const smc::hardware::IdentPlan& plan);
  /// Stops the run under way (its recording is kept); the sequence ends with failed("cancelled ...").
  void cancel();

 signals:
  /// Test `index` (0-based) of `count` starts (its parameters are being written).
  void test_started(int index, int count, const QString& name);
  /// Test `index` ended complete, with every sample; its files are written.
  void test_finished(int index, const smc::hardware::IdentTestResult& result);
  /// Every test of the plan is recorded (`results`: one per test, in order).
  void finished(const QVector<smc::hardware::IdentTestResult>& results);
  /// The sequence stopped: `message` names the test and the reason; `results` holds the tests done
  /// (and the failed one, whose recording is kept).
  void failed(const QString& message, const QVector<smc::hardware::IdentTestResult>& results);

 private:
  enum class Phase { idle, common, test_params, running };
  void on_upload(const UploadResult& r);
  void on_run_finished(const RunSummary& s);
  void on_command_failed(const QString& why);
  void on_state(LinkState s, const QString& why);
  void next_test();
  void start_test_run();
  /// Writes DIR/<name>/run.json (the plan's text plus the link's accounting); empty or the error.
  QString write_run_json(const IdentTestPlan& t, const RunSummary& s) const;
  void fail(const QString& message);

  TargetLink& link_;
  IdentPlan plan_;
  Phase phase_ = Phase::idle;
  int index_ = -1;
  bool cancelled_ = false;
  QVector<IdentTestResult> results_;
};

}  // namespace smc::hardware

Q_DECLARE_METATYPE(smc::hardware::IdentPlan)
Q_DECLARE_METATYPE(smc::hardware::IdentTestResult)
