#include "ui/sweep_runner.h"

#include <algorithm>

namespace smc::ui {

SweepRunner::SweepRunner(QObject* parent) : QObject(parent) {
  poll_.setInterval(50);
  connect(&poll_, &QTimer::timeout, this, &SweepRunner::poll);
}

SweepRunner::~SweepRunner() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

bool SweepRunner::start(model::SweepSpec spec, unsigned jobs) {
  if (running()) return false;
  spec_ = std::make_shared<const model::SweepSpec>(std::move(spec));
  rows_.clear();
  rows_.reserve(std::min<std::size_t>(spec_->point_count(), 100'000));
  stop_ = false;
  done_ = false;
  elapsed_s_ = 0.0;
  clock_.start();
  // The thread owns a reference to the spec: it outlives any later start().
  thread_ = std::thread([this, spec = spec_, jobs] {
    model::run_points(*spec, 0, 1, jobs, &stop_, [&](std::size_t k, const model::PointResult& r) {
      Row row{model::sweep_point(*spec, k), r};
      const std::lock_guard lock(mutex_);
      incoming_.push_back(std::move(row));
      return true;
    });
    done_ = true;
  });
  poll_.start();
  return true;
}

void SweepRunner::cancel() {
  stop_ = true;
}

void SweepRunner::poll() {
  const bool done = done_;  // read before taking the rows: every row of a done run is then in incoming_
  std::vector<Row> batch;
  {
    const std::lock_guard lock(mutex_);
    batch.swap(incoming_);
  }
  elapsed_s_ = static_cast<double>(clock_.nsecsElapsed()) * 1e-9;
  if (!batch.empty()) {
    const std::size_t first = rows_.size();
    for (auto& r : batch) rows_.push_back(std::move(r));
    emit rowsAdded(first, batch.size());
  }
  if (done) {
    poll_.stop();
    thread_.join();  // the thread has returned from its function: this does not wait
    emit finished(rows_.size() < spec_->point_count());
  }
}

std::string SweepRunner::results_csv() const {
  if (!spec_) return {};
  std::string text = model::sweep_csv_header(*spec_);
  for (const auto& r : rows_) text += model::sweep_csv_row(*spec_, r.point, r.result);
  return text;
}

}  // namespace smc::ui
