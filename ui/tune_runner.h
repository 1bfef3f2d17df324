#pragma once
// A tuning run for the workbench: model::run_tuning() on a thread of its own with a WorkerPool of
// `jobs` threads, its progress handed to the UI thread by a 100 ms poll (the UI thread never waits for
// an evaluation; no nested event loop; ui/worker_handoff.h).
//
// Inputs: start(spec, jobs), cancel() (the tuning ends after the current generation). Outputs:
// progress() - one entry per generation or polish step: evaluations, best cost and best gains so far;
// progressed() after a poll that brought entries; finished() once the thread has ended, with result().
#include <QObject>
#include <memory>
#include <optional>
#include <vector>

#include "model/tune.h"
#include "ui/worker_handoff.h"

namespace smc::ui {

class TuneRunner : public QObject {
  Q_OBJECT
 public:
  struct Step {
    std::string phase;
    long evaluations = 0;
    double best_cost = 0;
    std::vector<double> best_gains;
  };

  explicit TuneRunner(QObject* parent = nullptr);
  ~TuneRunner() override = default;  ///< cancels and waits for the current generation

  bool start(model::TuneSpec spec, unsigned jobs = 0);  ///< false while one is running
  void cancel() { job_.request_stop(); }
  bool running() const { return job_.running(); }

  const model::TuneSpec* spec() const { return spec_.get(); }
  const std::vector<Step>& progress() const { return steps_; }
  /// The finished tuning's result (none while running or before the first).
  const std::optional<model::TuneResult>& result() const { return result_; }

 signals:
  void progressed();
  void finished();

 private:
  std::shared_ptr<const model::TuneSpec> spec_;
  std::vector<Step> steps_;
  std::optional<model::TuneResult> result_;
  WorkerHandoff<Step, model::TuneResult> job_{100};  // last: its thread is joined first
};

}  // namespace smc::ui
