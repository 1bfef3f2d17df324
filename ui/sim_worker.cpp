#include "ui/sim_worker.h"

#include <chrono>

#include "model/runner.h"
#include "model/sinks.h"

namespace smc::ui {
namespace {

using Clock = std::chrono::steady_clock;

// Pushes every sample into the ring; when the UI falls behind, waits (without spinning hot) unless
// a stop is requested - then the remaining samples of the chunk are dropped.
class RingSink : public model::SampleSink {
 public:
  RingSink(SpscRing<model::Sample>& ring, const std::atomic<bool>& stop) : ring_(ring), stop_(stop) {}
  void on_sample(const model::Sample& s) override {
    while (!ring_.push(s)) {
      if (stop_.load(std::memory_order_relaxed)) return;
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  }

 private:
  SpscRing<model::Sample>& ring_;
  const std::atomic<bool>& stop_;
};

// Sleeps until `until`, in slices, returning early on stop.
void sleep_until(Clock::time_point until, const std::atomic<bool>& stop) {
  while (!stop.load(std::memory_order_relaxed)) {
    const auto now = Clock::now();
    if (now >= until) return;
    std::this_thread::sleep_for(std::min<Clock::duration>(until - now, std::chrono::milliseconds(2)));
  }
}

}  // namespace

SimWorker::SimWorker(QObject* parent) : SampleSource(parent) {
  drain_timer_.setInterval(30);
  connect(&drain_timer_, &QTimer::timeout, this, &SimWorker::drain);
  batch_.reserve(ring_.capacity());
}

SimWorker::~SimWorker() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

bool SimWorker::start(const model::Scenario& s, Pacing pacing) {
  RunStart st;
  st.run.scenario = s;
  return start(st, pacing);
}

bool SimWorker::start(const RunStart& run, Pacing pacing) {
  if (active_) return false;
  const model::Scenario& s = run.run.scenario;
  if (thread_.joinable()) thread_.join();
  stop_.store(false);
  done_.store(false);
  sim_t_.store(model::start_time_s(s));
  wall_s_.store(0.0);
  active_ = true;
  t0_ = Clock::now();
  emit runBegun(run);
  thread_ = std::thread(&SimWorker::thread_main, this, s, pacing);
  drain_timer_.start();
  return true;
}

void SimWorker::stop() {
  stop_.store(true, std::memory_order_relaxed);
}

double SimWorker::wall_time_s() const {
  if (!active_) return wall_s_.load(std::memory_order_relaxed);
  return std::chrono::duration<double>(Clock::now() - t0_).count();
}

void SimWorker::thread_main(model::Scenario s, Pacing pacing) {
  const auto t0 = Clock::now();
  model::MetricsSink metrics = model::metrics_sink(s);  // as model::run_scenario
  RingSink ring(ring_, stop_);
  model::FanOutSink fan({&metrics, &ring});
  model::ClosedLoop loop(s);
  const double pos_rate_Hz = s.drive.f_current_Hz / s.drive.position_divider;
  const long chunk = std::max(1L, static_cast<long>(pos_rate_Hz * 5e-3));  // ~5 ms simulated
  const double t_begin = loop.time_s();
  const double speed = pacing == Pacing::slow_motion ? kSlowMotionFactor : 1.0;
  bool stopped = false;
  auto paused_wall = Clock::duration::zero();
  while (true) {
    while (paused_.load(std::memory_order_relaxed) && !stop_.load(std::memory_order_relaxed)) {
      const auto p0 = Clock::now();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      paused_wall += Clock::now() - p0;
    }
    if (stop_.load(std::memory_order_relaxed)) {
      stopped = true;
      break;
    }
    const bool more = loop.advance(chunk, fan);
    sim_t_.store(loop.time_s(), std::memory_order_relaxed);
    if (!more) break;
    if (pacing != Pacing::as_fast_as_possible) {
      const auto due = std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>((loop.time_s() - t_begin) / speed));
      sleep_until(t0 + paused_wall + due, stop_);
    }
  }
  fan.finish();
  result_.metrics = metrics.metrics();
  result_.outcome = loop.outcome();
  if (stopped && result_.outcome.end == model::RunOutcome::End::completed)
    result_.outcome.end = model::RunOutcome::End::stopped;
  result_.outcome.t_end_s = loop.time_s();
  result_.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  wall_s_.store(result_.wall_s, std::memory_order_relaxed);
  done_.store(true, std::memory_order_release);
  // Wake the UI now rather than at the next timer tick (posting an event is thread-safe).
  QMetaObject::invokeMethod(this, &SimWorker::drain, Qt::QueuedConnection);
}

void SimWorker::drain() {
  if (!active_) return;
  const bool done = done_.load(std::memory_order_acquire);  // before the pop: nothing is missed
  batch_.resize(ring_.capacity());
  batch_.resize(ring_.pop_bulk(batch_.data(), batch_.size()));
  if (!batch_.empty()) emit samplesArrived(batch_);
  if (done && ring_.size() == 0) {
    thread_.join();  // the thread has returned from its work: this does not block
    active_ = false;
    drain_timer_.stop();
    RunEnd end;
    end.end = result_.outcome.end;
    if (result_.outcome.fault) end.message = QString::fromStdString(result_.outcome.fault->message);
    end.metrics = result_.metrics;
    emit runEnded(end);
    emit finished(result_);
  }
}

}  // namespace smc::ui
