#include "ui/ident_runner.h"

#include "identify/replay.h"

namespace smc::ui {

// The source's reports, on the worker thread: queued for the UI thread's poll.
class IdentRunner::Sink : public IdentSink {
 public:
  explicit Sink(IdentRunner& r) : runs(r.request_.tests.size()), r_(r) {}
  void test_started(std::size_t index, double duration_s) override {
    Trace t;
    t.test = test_name(index);
    t.duration_s = duration_s;
    const std::lock_guard lock(r_.mutex_);
    r_.events_.push_back({Event::started, index, std::move(t)});
    r_.incoming_status_.phase = Phase::acquiring;
    r_.incoming_status_.test = index;
    r_.incoming_status_.test_t_s = 0;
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
    const std::lock_guard lock(r_.mutex_);
    r_.incoming_status_.test_t_s = samples.back().t_s;
    r_.events_.push_back({Event::samples, index, std::move(t)});
  }
  void test_done(std::size_t index, identify::RecordedRun run) override {
    Trace t = trace_of(run, test_name(index));
    runs.at(index) = std::move(run);
    const std::lock_guard lock(r_.mutex_);
    r_.events_.push_back({Event::done, index, std::move(t)});
  }
  bool stop_requested() const override { return r_.stop_; }
  const std::atomic<bool>* stop_flag() const override { return &r_.stop_; }

  std::vector<std::optional<identify::RecordedRun>> runs;

 private:
  std::string test_name(std::size_t index) const {
    return control::kIdentTestNames.names[static_cast<int>(r_.request_.tests.at(index))];
  }
  IdentRunner& r_;
};

IdentRunner::IdentRunner(QObject* parent) : QObject(parent) {
  poll_.setInterval(100);
  connect(&poll_, &QTimer::timeout, this, &IdentRunner::poll);
}

IdentRunner::~IdentRunner() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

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
  incoming_status_ = status_;
  result_.reset();
  runs_.clear();
  error_.clear();
  events_.clear();
  out_ = Outcome{};
  stop_ = false;
  done_ = false;
  thread_ = std::thread([this, source = std::move(source), options = std::move(options)]() mutable {
    work(std::move(source), std::move(options));
  });
  poll_.start();
  return true;
}

void IdentRunner::work(std::shared_ptr<IdentSource> source, identify::IdentifyOptions options) {
  Outcome out;
  Sink sink(*this);
  const std::string acquired = source->acquire(request_, sink);
  for (auto& r : sink.runs)
    if (r) out.runs.push_back(std::move(*r));
  if (stop_) {
    out.error = "cancelled";
  } else if (!acquired.empty()) {
    out.error = acquired;
  } else if (out.runs.size() != request_.tests.size()) {
    out.error = "the source ended without every test's recording";
  } else {
    {
      const std::lock_guard lock(mutex_);
      incoming_status_.phase = Phase::fitting;
    }
    options.progress = [this](const identify::FitProgress& p) {
      const std::lock_guard lock(mutex_);
      incoming_status_.fit = p;
      ++incoming_status_.fit_iterations;
      return !stop_;
    };
    // The start: the first recording's plant (what the drive's scenario says the machine is).
    auto r = identify::identify_plant(out.runs, out.runs.front().scenario.plant, options);
    if (auto* e = std::get_if<std::string>(&r)) {
      out.error = stop_ ? std::string("cancelled") : *e;
    } else {
      out.result = std::get<identify::IdentifyResult>(std::move(r));
      // Measured against the identified plant's replay, per test.
      for (std::size_t k = 0; k < out.runs.size(); ++k) {
        Trace t = trace_of(out.runs[k], control::kIdentTestNames.names[static_cast<int>(request_.tests[k])]);
        identify::ChannelData sim;
        std::string why;
        identify::replay_run(out.runs[k], out.result->plant, sim,
                             why);  // a short replay keeps what it reached
        t.simulated = std::move(sim);
        out.traces.push_back(std::move(t));
      }
    }
  }
  out_ = std::move(out);
  done_ = true;  // release: out_ is complete before the UI thread sees done_
}

void IdentRunner::poll() {
  const bool done = done_;
  std::vector<Event> batch;
  {
    const std::lock_guard lock(mutex_);
    batch.swap(events_);
    status_ = incoming_status_;
  }
  for (auto& e : batch) {
    if (e.index >= traces_.size()) continue;
    Trace& t = traces_[e.index];
    switch (e.kind) {
      case Event::started:
        t = std::move(e.data);
        break;
      case Event::samples:
        t.has = e.data.has;
        t.t_s.insert(t.t_s.end(), e.data.t_s.begin(), e.data.t_s.end());
        for (std::size_t c = 0; c < identify::kFitChannelCount; ++c)
          t.measured[c].insert(t.measured[c].end(), e.data.measured[c].begin(), e.data.measured[c].end());
        break;
      case Event::done:
        t = std::move(e.data);
        break;
    }
  }
  if (!done) {
    emit progressed();
    return;
  }
  poll_.stop();
  thread_.join();
  Outcome out = std::move(out_);
  runs_ = std::move(out.runs);
  result_ = std::move(out.result);
  if (!out.traces.empty()) traces_ = std::move(out.traces);
  error_ = QString::fromStdString(out.error);
  status_.phase = result_ ? Phase::done : (stop_ ? Phase::cancelled : Phase::failed);
  emit progressed();
  emit finished();
}

}  // namespace smc::ui
