#pragma once
// The Identify dock's worker (issue 11 section 4): the identification tests from an IdentSource
// (ui/ident_source.h), then the output-error fit (identify::identify_plant), on a thread of their
// own (ui/worker_handoff.h); everything reaches the UI thread through its 100 ms poll (the UI thread
// never waits for a test or a fit iteration; no nested event loop).
//
// Inputs: start(source, request, fit options), cancel() (the source stops its test, the fit stops
//   after its current iteration). Outputs: traces() - per test its measured channels as they arrive
//   (live), after the fit also the replay of the identified plant (simulated, for measured vs
//   simulated and the residuals); status() - the phase, the test under way and its time, the fit's
//   pass, iteration and cost; after finished(): result() (the estimates) and runs() (the
//   recordings fitted), or error() / cancelled().
#include <QObject>
#include <QString>
#include <array>
#include <atomic>
#include <memory>
#include <optional>
#include <vector>

#include "identify/identify.h"
#include "ui/ident_source.h"
#include "ui/worker_handoff.h"

namespace smc::ui {

class IdentRunner : public QObject {
  Q_OBJECT
 public:
  using Channels = std::array<std::vector<double>, identify::kFitChannelCount>;
  struct Trace {
    std::string test;  ///< "dc"
    double duration_s = 0;
    std::vector<double> t_s;
    Channels measured;
    Channels simulated;  ///< after the fit: the replay of the identified plant (else empty)
    std::array<bool, identify::kFitChannelCount> has{};
    bool complete = false;
  };
  enum class Phase { idle, acquiring, fitting, done, failed, cancelled };
  struct Status {
    Phase phase = Phase::idle;
    std::size_t test = 0;       ///< the test under way (acquiring)
    double test_t_s = 0;        ///< its latest sample's time
    identify::FitProgress fit;  ///< the latest fit iteration (fitting)
    int fit_iterations = 0;     ///< iterations so far, both passes
  };

  explicit IdentRunner(QObject* parent = nullptr) : QObject(parent) {}
  ~IdentRunner() override = default;  ///< cancels and waits (the handoff's destructor)

  /// false while one is running.
  bool start(std::shared_ptr<IdentSource> source, IdentRequest request, identify::IdentifyOptions options);
  void cancel() { job_.request_stop(); }
  bool running() const { return job_.running(); }

  const IdentRequest& request() const { return request_; }
  const std::vector<Trace>& traces() const { return traces_; }
  const Status& status() const { return status_; }
  const std::optional<identify::IdentifyResult>& result() const { return result_; }
  const std::vector<identify::RecordedRun>& runs() const { return runs_; }
  QString error() const { return error_; }
  bool cancelled() const { return status_.phase == Phase::cancelled; }

  /// A recording's rows as a trace (t from the run's start time and its position ticks).
  static Trace trace_of(const identify::RecordedRun& run, const std::string& test);

 signals:
  void progressed();
  void finished();

 private:
  class Sink;
  struct Event {
    enum Kind { started, samples, done, progress } kind;
    std::size_t index;
    Trace data;    ///< started: test and duration; samples: rows to append; done: the whole trace
    Status after;  ///< the worker's status after this event
  };
  struct Outcome {
    std::optional<identify::IdentifyResult> result;
    std::vector<identify::RecordedRun> runs;
    std::vector<Trace> traces;
    std::string error;
    bool cancelled = false;
  };
  Outcome work(std::shared_ptr<IdentSource> source, identify::IdentifyOptions options,
               const WorkerHandoff<Event, Outcome>::Post& post, const std::atomic<bool>& stop);
  void on_events(std::vector<Event>& batch);
  void on_done(Outcome out);

  IdentRequest request_;  ///< read-only while the worker runs
  std::vector<Trace> traces_;
  Status status_;
  std::optional<identify::IdentifyResult> result_;
  std::vector<identify::RecordedRun> runs_;
  QString error_;
  WorkerHandoff<Event, Outcome> job_{100};  // last: its thread is joined before the members above go
};

}  // namespace smc::ui
