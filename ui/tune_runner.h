#pragma once
// A tuning run for the workbench: model::run_tuning() on a thread of its own with a WorkerPool of
// `jobs` threads, its progress handed to the UI thread by a 100 ms poll (the UI thread never waits for
// an evaluation; no nested event loop).
//
// Inputs: start(spec, jobs), cancel() (the tuning ends after the current generation). Outputs:
// progress() - one entry per generation or polish step: evaluations, best cost and best gains so far;
// progressed() after a poll that brought entries; finished() once the thread has ended, with result().
#include <QObject>
#include <QTimer>
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "model/tune.h"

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
  ~TuneRunner() override;  ///< cancels and waits for the current generation

  bool start(model::TuneSpec spec, unsigned jobs = 0);  ///< false while one is running
  void cancel() { stop_ = true; }
  bool running() const { return thread_.joinable(); }

  const model::TuneSpec* spec() const { return spec_.get(); }
  const std::vector<Step>& progress() const { return steps_; }
  /// The finished tuning's result (none while running or before the first).
  const std::optional<model::TuneResult>& result() const { return result_; }

 signals:
  void progressed();
  void finished();

 private:
  void poll();

  std::shared_ptr<const model::TuneSpec> spec_;
  std::vector<Step> steps_;
  std::optional<model::TuneResult> result_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> done_{false};
  std::mutex mutex_;
  std::vector<Step> incoming_;            // guarded by mutex_
  std::optional<model::TuneResult> out_;  // written by the thread before done_
  QTimer poll_;
};

}  // namespace smc::ui
