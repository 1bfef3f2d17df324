#pragma once
// Runs one closed-loop scenario on a std::thread and streams its samples to the UI thread.
//
//   worker thread: ClosedLoop::advance() in chunks of ~5 ms simulated time -> MetricsSink + SpscRing
//                  (pacing: sleeps by wall clock between chunks; stop: std::atomic<bool>)
//   UI thread:     a QTimer (30 ms) drains the ring in bulk -> samplesArrived(batch);
//                  when the thread is done and the ring empty -> runEnded(end), finished(result)
// A SampleSource (ui/sample_source.h): start() announces the run (runBegun) before the thread starts.
// The UI thread never waits for the simulation: stop() only raises the flag, and the thread is
// joined once it has already signalled that it is done.
#include <QObject>
#include <QTimer>
#include <atomic>
#include <thread>
#include <vector>

#include "model/closed_loop.h"
#include "model/metrics.h"
#include "model/scenario.h"
#include "ui/sample_source.h"
#include "ui/spsc_ring.h"

namespace smc::ui {

enum class Pacing { as_fast_as_possible = 0, real_time = 1, slow_motion = 2 };

struct RunResult {
  model::Metrics metrics;
  model::RunOutcome outcome;
  double wall_s = 0.0;
};

class SimWorker : public SampleSource {
  Q_OBJECT
 public:
  explicit SimWorker(QObject* parent = nullptr);
  ~SimWorker() override;

  /// Starts a run of the valid scenario run.run.scenario (runBegun(run) first); false if one is
  /// still in progress.
  bool start(const RunStart& run, Pacing pacing);
  bool start(const model::Scenario& s, Pacing pacing);  ///< a run with no name, colour or flags
  void stop() override;  ///< asynchronous: runEnded() and finished() follow within a chunk
  void set_paused(bool paused) { paused_.store(paused, std::memory_order_relaxed); }
  bool paused() const { return paused_.load(std::memory_order_relaxed); }
  bool running() const override { return active_; }
  double sim_time_s() const { return sim_t_.load(std::memory_order_relaxed); }
  double wall_time_s() const;

  static constexpr double kSlowMotionFactor = 0.1;  ///< simulated seconds per wall second

 signals:
  void finished(const smc::ui::RunResult& result);

 private:
  void thread_main(model::Scenario s, Pacing pacing);
  void drain();

  SpscRing<model::Sample> ring_{1u << 14};
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> paused_{false};
  std::atomic<bool> done_{false};
  std::atomic<double> sim_t_{0.0};
  std::atomic<double> wall_s_{0.0};
  RunResult result_;  ///< written by the thread before done_ (release), read after (acquire)
  bool active_ = false;
  QTimer drain_timer_;
  std::vector<model::Sample> batch_;
  std::chrono::steady_clock::time_point t0_{};
};

}  // namespace smc::ui
