#pragma once
// A sweep run for the workbench: model::run_points() on a thread of its own (which spreads the points
// over every core), its results handed to the UI thread by a 50 ms poll (ui/worker_handoff.h) - the
// UI thread never waits for a point, and there is no nested event loop.
//
// Inputs: start(spec) (a spec read by model/sweep_spec.h), cancel(). Outputs: rows() - one per point
// handed over, in point order (model::run_points keeps the order), the point and its result;
// rowsAdded(first, count) after each poll that brought rows; finished(cancelled) once the thread has
// ended. results_csv(): the rows as the CLI's results.csv (model::sweep_csv_header / sweep_csv_row),
// so "Save results..." writes the same bytes as `smc-sim sweep` for the same spec.
#include <QElapsedTimer>
#include <QObject>
#include <memory>
#include <string>
#include <vector>

#include "model/sweep.h"
#include "ui/worker_handoff.h"

namespace smc::ui {

class SweepRunner : public QObject {
  Q_OBJECT
 public:
  struct Row {
    model::SweepPoint point;
    model::PointResult result;
  };

  explicit SweepRunner(QObject* parent = nullptr);
  ~SweepRunner() override = default;  ///< cancels and waits for the points under way (milliseconds)

  /// Starts the sweep (jobs 0: every core); false while one is running.
  bool start(model::SweepSpec spec, unsigned jobs = 0);
  /// Asks the run to stop: the points under way finish, then finished(true).
  void cancel();
  bool running() const { return job_.running(); }

  /// The spec of the current or last sweep (null before the first).
  const model::SweepSpec* spec() const { return spec_.get(); }
  const std::vector<Row>& rows() const { return rows_; }
  std::size_t total() const { return spec_ ? spec_->point_count() : 0; }
  double elapsed_s() const { return elapsed_s_; }
  double rate_per_s() const { return elapsed_s_ > 0 ? static_cast<double>(rows_.size()) / elapsed_s_ : 0.0; }
  /// The row of point k, or null (not run, or handed over after a gap that cancel left).
  const Row* row(std::size_t k) const {
    return k < rows_.size() && rows_[k].point.index == k ? &rows_[k] : nullptr;
  }
  /// results.csv's text for the rows so far.
  std::string results_csv() const;

 signals:
  void rowsAdded(std::size_t first, std::size_t count);
  void finished(bool cancelled);

 private:
  std::shared_ptr<const model::SweepSpec> spec_;
  std::vector<Row> rows_;
  QElapsedTimer clock_;
  double elapsed_s_ = 0.0;
  WorkerHandoff<Row, bool> job_{50};  // last: its thread is joined before the members above go
};

}  // namespace smc::ui
