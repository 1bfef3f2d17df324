#pragma once
// A fixed set of std::thread workers that run a batch of independent tasks and wait for all of them.
//
// Inputs: a task count n and a function task(i) for i in [0, n). Output: every task has run once when
// run() returns. Tasks are handed out by an atomic counter, so which thread runs which task varies;
// callers write each result to slot i, which makes the outcome independent of the number of workers
// (the tuner's candidates, model/tune.h). jobs = 1 runs the tasks on the calling thread, in order.
// The first exception a task throws is rethrown by run() after the batch has finished.
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace smc::model {

class WorkerPool {
 public:
  /// jobs: threads that run tasks (the calling thread is one of them); 0: all cores.
  explicit WorkerPool(unsigned jobs = 0);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  unsigned jobs() const { return jobs_; }

  /// Runs task(0) .. task(n - 1), on every worker and the calling thread; returns when all are done.
  /// Not re-entrant: one batch at a time, from one thread.
  void run(std::size_t n, const std::function<void(std::size_t)>& task);

  /// The number of cores (std::thread::hardware_concurrency, at least 1).
  static unsigned cores();

 private:
  void worker_loop();
  void drain();  // takes tasks of the current batch until none is left

  unsigned jobs_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t)>* task_ = nullptr;
  std::size_t n_ = 0, next_ = 0, finished_ = 0;
  unsigned long batch_ = 0;  // counts batches, so a worker takes part in each once
  bool quit_ = false;
  std::exception_ptr error_;
};

}  // namespace smc::model
