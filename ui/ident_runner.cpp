#include "ui/ident_runner.h"

#include "identify/replay.h"

namespace smc::ui {

// The source's reports, on the worker thread: posted for the UI thread's poll, each with the status
// it leaves.
class IdentRunner::Sink : public IdentSink {
 public:
  Sink(const IdentRunner& r, const WorkerHandoff<Event, Outcome>::Post& post, const std::atomic<bool>& stop)
      : runs(r.request_.tests.size()), r_(r), post_(post), stop_(stop) {
    status.phase = Phase::acquiring;
  }
  void test_started(std::size_t index, double duration_s) override {
    Trace t;
    t.test = test_name(index);
    t.duration_s = duration_s;
    status.phase = Phase::acquiring;
    status.test = index;
    status.test_t_s = 0;
    post(Event::started, index, std::move(t));
  }
  void test_samples(std::size_t index, std::span<const model::Sample> samples) override {
    if (samples.empty()) return;
    Trace t;
    t.has.fill(true);
    for (const auto& s : samples) {
      t.t_s.push_back(s.t_s);
      for (std::size_t c = 0; c < identify::kFitChannelCount; ++c)
        t.measured[c].push_back(s.*identify::kFitFields[c]);
    }
    status.test_t_s = samples.back().t_s;
    post(Event::samples, index, std::move(t));
  }
  void test_done(std::size_t index, identify::RecordedRun run) override {
    Trace t = trace_of(run, test_name(index));
    runs.at(index) = std::move(run);
    post(Event::done, index, std::move(t));
  }
  bool stop_requested() const override { return stop_; }
  const std::atomic<bool>* stop_flag() const override { return &stop_; }

  void post(Event::Kind kind, std::size_t index = 0, Trace t = {}) {
    post_(Event{kind, index, std::move(t), status});
  }

  std::vector<std::optional<identify::RecordedRun>> runs;
  Status status;  ///< the worker's

 private:
  std::string test_name(std::size_t index) const {
    return control::kIdentTestNames.names[static_cast<int>(r_.request_.tests.at(index))];
  }
  const IdentRunner& r_;
  const WorkerHandoff<Event, Outcome>::Post& post_;
  const std::atomic<bool>& stop_;
};

IdentRunner::Trace IdentRunner::trace_of(const identify::RecordedRun& run, const std::string& test) {
  Trace t;
  t.test = test;
  t.has = run.has;
  t.complete = true;
  const double T_pos = static_cast<double>(run.scenario.drive.position_divider) /
                       static_cast<double>(run.scenario.drive.f_current_Hz);
  const double t0 = model::start_time_s(run.scenario);
  for (const long k : run.tick) t.t_s.push_back(t0 + static_cast<double>(k) * T_pos);
  t.duration_s = run.scenario.sim.duration_s;
  t.measured = run.measured;
  return t;
}

bool IdentRunner::start(std::shared_ptr<IdentSource> source, IdentRequest request,
                        identify::IdentifyOptions options) {
  if (running() || !source || request.tests.empty()) return false;
  request_ = std::move(request);  // read-only while the thread runs
  traces_.assign(request_.tests.size(), Trace{});
  for (std::size_t k = 0; k < traces_.size(); ++k)
    traces_[k].test = control::kIdentTestNames.names[static_cast<int>(request_.tests[k])];
  status_ = Status{};
  status_.phase = Phase::acquiring;
  result_.reset();
  runs_.clear();
  error_.clear();
  return job_.start(
      [this, source = std::move(source), options = std::move(options)](
          const WorkerHandoff<Event, Outcome>::Post& post, const std::atomic<bool>& stop) mutable {
        return work(std::move(source), std::move(options), post, stop);
      },
      [this](std::vector<Event>& batch) { on_events(batch); },
      [this](Outcome out) { on_done(std::move(out)); });
}

IdentRunner::Outcome IdentRunner::work(std::shared_ptr<IdentSource> source, identify::IdentifyOptions options,
                                       const WorkerHandoff<Event, Outcome>::Post& post,
                                       const std::atomic<bool>& stop) {
  Outcome out;
  Sink sink(*this, post, stop);
  const std::string acquired = source->acquire(request_, sink);
  for (auto& r : sink.runs)
    if (r) out.runs.push_back(std::move(*r));
  if (stop) {
    out.error = "cancelled";
    out.cancelled = true;
    return out;
  }
  if (!acquired.empty()) {
    out.error = acquired;
    return out;
  }
  if (out.runs.size() != request_.tests.size()) {
    out.error = "the source ended without every test's recording";
    return out;
  }
  sink.status.phase = Phase::fitting;
  sink.post(Event::progress);
  options.progress = [&sink, &stop](const identify::FitProgress& p) {
    sink.status.fit = p;
    ++sink.status.fit_iterations;
    sink.post(Event::progress);
    return !stop;
  };
  // The start: the first recording's plant (what the drive's scenario says the machine is).
  auto r = identify::identify_plant(out.runs, out.runs.front().scenario.plant, options);
  if (auto* e = std::get_if<std::string>(&r)) {
    out.cancelled = stop;
    out.error = stop ? std::string("cancelled") : *e;
    return out;
  }
  out.result = std::get<identify::IdentifyResult>(std::move(r));
  // Measured against the identified plant's replay, per test.
  for (std::size_t k = 0; k < out.runs.size(); ++k) {
    Trace t = trace_of(out.runs[k], control::kIdentTestNames.names[static_cast<int>(request_.tests[k])]);
    identify::ChannelData sim;
    std::string why;
    identify::replay_run(out.runs[k], out.result->plant, sim, why);  // a short replay keeps what it reached
    t.simulated = std::move(sim);
    out.traces.push_back(std::move(t));
  }
  return out;
}

void IdentRunner::on_events(std::vector<Event>& batch) {
  for (auto& e : batch) {
    status_ = e.after;
    if (e.kind == Event::progress || e.index >= traces_.size()) continue;
    Trace& t = traces_[e.index];
    switch (e.kind) {
      case Event::started:
      case Event::done:
        t = std::move(e.data);
        break;
      case Event::samples:
        t.has = e.data.has;
        t.t_s.insert(t.t_s.end(), e.data.t_s.begin(), e.data.t_s.end());
        for (std::size_t c = 0; c < identify::kFitChannelCount; ++c)
          t.measured[c].insert(t.measured[c].end(), e.data.measured[c].begin(), e.data.measured[c].end());
        break;
      case Event::progress:
        break;
    }
  }
  if (running()) emit progressed();  // the last batch is followed by on_done, which emits it
}

void IdentRunner::on_done(Outcome out) {
  runs_ = std::move(out.runs);
  result_ = std::move(out.result);
  if (!out.traces.empty()) traces_ = std::move(out.traces);
  error_ = QString::fromStdString(out.error);
  status_.phase = result_ ? Phase::done : (out.cancelled ? Phase::cancelled : Phase::failed);
  emit progressed();
  emit finished();
}

}  // namespace smc::ui
