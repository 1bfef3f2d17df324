#pragma once
// One background computation of a widget or runner: a std::thread runs `work`, which may hand items
// over as it goes and returns a result; a QTimer on the UI thread collects the items and, once `work`
// has returned, its result. The UI thread never waits for the work and there is no nested event loop.
// std::thread and std::mutex rather than QtConcurrent: ThreadSanitizer sees this handover (it does not
// see inside Qt's futex-based synchronisation).
//
// Inputs: start(work, on_items, on_done) with work(post, stop) -> Result run on the thread: post(Item)
//   hands an item over, stop is the cancel flag (request_stop(), and the destructor, set it).
// Outputs, on the UI thread: on_items(batch) after each poll that brought items (in posting order),
//   then on_done(result) once, after the last batch; the thread has ended by then, so running() is
//   false and on_done may start the next computation.
#include <QObject>
#include <QTimer>
#include <atomic>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

namespace smc::ui {

template <class Item, class Result>
class WorkerHandoff {
 public:
  using Post = std::function<void(Item)>;
  using OnItems = std::function<void(std::vector<Item>&)>;
  using OnDone = std::function<void(Result)>;

  explicit WorkerHandoff(int poll_ms) {
    timer_.setInterval(poll_ms);
    QObject::connect(&timer_, &QTimer::timeout, &timer_, [this] { poll(); });
  }
  ~WorkerHandoff() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();  // the work checks stop_ between its steps
  }
  WorkerHandoff(const WorkerHandoff&) = delete;
  WorkerHandoff& operator=(const WorkerHandoff&) = delete;

  bool running() const { return thread_.joinable(); }
  void request_stop() { stop_ = true; }

  /// Starts `work` (see above); false, and nothing started, while a computation runs.
  template <class Work>
  bool start(Work work, OnItems on_items, OnDone on_done) {
    if (running()) return false;
    stop_ = false;
    on_items_ = std::move(on_items);
    on_done_ = std::move(on_done);
    thread_ = std::thread([this, work = std::move(work)]() mutable {
      const Post post = [this](Item item) {
        const std::lock_guard lock(mutex_);
        incoming_.push_back(std::move(item));
      };
      Result r = work(post, static_cast<const std::atomic<bool>&>(stop_));
      const std::lock_guard lock(mutex_);  // after every post: poll() sees the result with the last items
      result_.emplace(std::move(r));
    });
    timer_.start();
    return true;
  }

 private:
  void poll() {
    std::vector<Item> batch;
    std::optional<Result> result;
    {
      const std::lock_guard lock(mutex_);
      batch.swap(incoming_);
      result.swap(result_);
    }
    if (!batch.empty() && on_items_) on_items_(batch);
    if (!result) return;
    timer_.stop();
    thread_.join();  // it has left its result: it is ending
    OnDone done = std::move(on_done_);
    if (done) done(std::move(*result));
  }

  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::vector<Item> incoming_;    // guarded by mutex_
  std::optional<Result> result_;  // guarded by mutex_
  OnItems on_items_;
  OnDone on_done_;
  QTimer timer_;
};

}  // namespace smc::ui
