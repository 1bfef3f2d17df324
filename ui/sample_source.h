#pragma once
// A source of samples for the workbench: the simulation (SimWorker), a target's telemetry
// (TargetRunSource), a recording file (RecordingSource). PlotJuggler's model: series by name, fed by
// pluggable sources, so every kind of run reaches the run list, plots, metrics and exports the same way.
//
// Outputs, in this order, for each run (a source has at most one run in progress):
//   runBegun(RunStart)       the run as the run list shows it (name, scenario, colour, flags) and the
//                            channels the source fills (name and unit; the other Sample fields are NaN)
//   samplesArrived(batch)    zero or more batches of model::Sample, in time order
//   runEnded(RunEnd)         how it ended and, when not completed, why
// RunFeed (ui/run_feed.h) is the one receiver. Starting is the source's own (each needs its own input:
// a scenario, a link, a file); stop() is asynchronous: runEnded() follows.
#include <QObject>
#include <QString>
#include <optional>
#include <vector>

#include "model/metrics.h"
#include "ui/run.h"

namespace smc::ui {

struct SourceChannel {
  QString name;  ///< a model::kSampleColumns name ("theta_err")
  QString unit;  ///< its unit ("rad")
};

/// The simulation fills every column of model::kSampleColumns.
std::vector<SourceChannel> all_sample_channels();

struct RunStart {
  Run run;  ///< what the run list shows; samples empty (may be reserved)
  std::vector<SourceChannel> channels;
};

struct RunEnd {
  model::RunOutcome::End end = model::RunOutcome::End::completed;
  QString reason;   ///< kept in Run::end_reason ("link lost: ..."); empty when it needs none
  QString message;  ///< for the user, not kept (a simulation's fault)
  /// Computed alongside by the source (the simulation's); when absent, from the run's samples.
  std::optional<model::Metrics> metrics;
};

class SampleSource : public QObject {
  Q_OBJECT
 public:
  using QObject::QObject;
  virtual bool running() const = 0;  ///< a run is in progress
  virtual void stop() = 0;           ///< asynchronous; runEnded() follows

 signals:
  void runBegun(const smc::ui::RunStart& start);
  void samplesArrived(const std::vector<smc::model::Sample>& batch);
  void runEnded(const smc::ui::RunEnd& end);
};

}  // namespace smc::ui
