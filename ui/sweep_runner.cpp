#include "ui/sweep_runner.h"

#include <algorithm>

namespace smc::ui {

SweepRunner::SweepRunner(QObject* parent) : QObject(parent) {}

bool SweepRunner::start(model::SweepSpec spec, unsigned jobs) {
  if (running()) return false;
  spec_ = std::make_shared<const model::SweepSpec>(std::move(spec));
  rows_.clear();
  rows_.reserve(std::min<std::size_t>(spec_->point_count(), 100'000));
  elapsed_s_ = 0.0;
  clock_.start();
  // The work owns a reference to the spec: it outlives any later start().
  auto work = [spec = spec_, jobs](const auto& post, const std::atomic<bool>& stop) {
    model::run_points(*spec, 0, 1, jobs, &stop, [&](std::size_t k, const model::PointResult& r) {
      post(Row{model::sweep_point(*spec, k), r});
      return true;
    });
    return true;
  };
  auto on_rows = [this](std::vector<Row>& batch) {
    elapsed_s_ = static_cast<double>(clock_.nsecsElapsed()) * 1e-9;
    const std::size_t first = rows_.size();
    for (auto& r : batch) rows_.push_back(std::move(r));
    emit rowsAdded(first, batch.size());
  };
  auto on_done = [this](bool) {
    elapsed_s_ = static_cast<double>(clock_.nsecsElapsed()) * 1e-9;
    emit finished(rows_.size() < spec_->point_count());
  };
  return job_.start(std::move(work), on_rows, on_done);
}

void SweepRunner::cancel() {
  job_.request_stop();
}

std::string SweepRunner::results_csv() const {
  if (!spec_) return {};
  std::string text = model::sweep_csv_header(*spec_);
  for (const auto& r : rows_) text += model::sweep_csv_row(*spec_, r.point, r.result);
  return text;
}

}  // namespace smc::ui
