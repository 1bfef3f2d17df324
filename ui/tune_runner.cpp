#include "ui/tune_runner.h"

#include "model/worker_pool.h"

namespace smc::ui {

TuneRunner::TuneRunner(QObject* parent) : QObject(parent) {}

bool TuneRunner::start(model::TuneSpec spec, unsigned jobs) {
  if (running()) return false;
  spec_ = std::make_shared<const model::TuneSpec>(std::move(spec));
  steps_.clear();
  result_.reset();
  auto work = [spec = spec_, jobs](const auto& post, const std::atomic<bool>& stop) {
    model::WorkerPool pool(jobs);
    return model::run_tuning(
        *spec, pool,
        [&](const model::TuneProgress& p) {
          post(Step{p.phase, p.evaluations, p.best_cost,
                    p.best_gains ? *p.best_gains : std::vector<double>{}});
        },
        &stop);
  };
  auto on_steps = [this](std::vector<Step>& batch) {
    for (auto& s : batch) steps_.push_back(std::move(s));
    emit progressed();
  };
  auto on_done = [this](model::TuneResult r) {
    result_ = std::move(r);
    emit finished();
  };
  return job_.start(std::move(work), on_steps, on_done);
}

}  // namespace smc::ui
