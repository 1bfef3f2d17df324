#include "ui/tune_runner.h"

#include "model/worker_pool.h"

namespace smc::ui {

TuneRunner::TuneRunner(QObject* parent) : QObject(parent) {
  poll_.setInterval(100);
  connect(&poll_, &QTimer::timeout, this, &TuneRunner::poll);
}

TuneRunner::~TuneRunner() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

bool TuneRunner::start(model::TuneSpec spec, unsigned jobs) {
  if (running()) return false;
  spec_ = std::make_shared<const model::TuneSpec>(std::move(spec));
  steps_.clear();
  result_.reset();
  out_.reset();
  stop_ = false;
  done_ = false;
  thread_ = std::thread([this, spec = spec_, jobs] {
    model::WorkerPool pool(jobs);
    auto r = model::run_tuning(
        *spec, pool,
        [this](const model::TuneProgress& p) {
          Step s{p.phase, p.evaluations, p.best_cost, p.best_gains ? *p.best_gains : std::vector<double>{}};
          const std::lock_guard lock(mutex_);
          incoming_.push_back(std::move(s));
        },
        &stop_);
    out_ = std::move(r);
    done_ = true;  // release: out_ is complete before the UI thread sees done_
  });
  poll_.start();
  return true;
}

void TuneRunner::poll() {
  const bool done = done_;
  std::vector<Step> batch;
  {
    const std::lock_guard lock(mutex_);
    batch.swap(incoming_);
  }
  if (!batch.empty()) {
    for (auto& s : batch) steps_.push_back(std::move(s));
    emit progressed();
  }
  if (done) {
    poll_.stop();
    thread_.join();
    result_ = std::move(out_);
    emit finished();
  }
}

}  // namespace smc::ui
