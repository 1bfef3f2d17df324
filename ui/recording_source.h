#pragma once
// A recording file (the CSV the recorder writes for a hardware run: the Target dock's "Record to
// CSV", `smc-link run --record`) replayed as a run, through the same feed as a live one.
//
// Inputs: the file (read with hardware::read_recording) and the scenario the run is shown with - a
// recording holds no scenario, so the caller gives the editor's: its phi bounds the metrics, and its
// start time (model::start_time_s: 0, or the pre-roll) is t = 0 of the recording, as for the live run.
// Outputs: runBegun (a hardware run named "REC <file>"), one batch of samples, runEnded (completed,
// or the end line's reason; "cut short" when a format-2 file has no end line, "end not recorded" for
// format 1, which has none). The channels are mapped to
// Sample fields as the telemetry is (ui/telemetry_samples.h), and t is computed from the ticks as for
// the live run, so the samples and metrics equal the live run's that wrote the file.
#include <QString>
#include <QStringList>
#include <variant>
#include <vector>

#include "hardware/telemetry_recorder.h"
#include "model/scenario.h"
#include "ui/sample_source.h"

namespace smc::ui {

struct RecordedRun {
  std::vector<model::Sample> samples;
  std::vector<SourceChannel> channels;  ///< the mapped ones
  QStringList ignored;                  ///< "name [unit]: why" (ui/telemetry_samples.h)
  RunEnd end;
};

/// The samples of a parsed recording; t0_s: the time of its first tick. Fails (with the reason)
/// when no channel maps to a sample field or the tick rate is 0.
std::variant<RecordedRun, QString> recorded_run(const hardware::Recording& rec, double t0_s);

class RecordingSource : public SampleSource {
  Q_OBJECT
 public:
  using SampleSource::SampleSource;
  /// Reads `path` and feeds it as one run (runBegun, samplesArrived, runEnded before this returns).
  /// Empty on success, else the reason naming the file (nothing is fed).
  QString open(const QString& path, const model::Scenario& scenario);
  bool running() const override { return false; }  ///< a replay is fed whole
  void stop() override {}
  const QStringList& ignored() const { return ignored_; }  ///< of the last file opened

 private:
  QStringList ignored_;
};

}  // namespace smc::ui
