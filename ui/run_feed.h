#pragma once
// The one path from a sample source into the workbench: every run - simulated, on a target, or
// replayed from a recording - enters the run list, the plots, the metrics (and so the table,
// cursors, exports and sessions, which read the run list) here and nowhere else.
//
// Inputs: the signals of each SampleSource given to add_source() (ui/sample_source.h), or the same
// three calls made directly (begin, append, end). Outputs: a Run in the RunListModel (added at
// begin, samples appended, metrics and end filled in and marked complete at end), the plots fed and
// following the run; runBegun / samplesAdded / runEnded once the run list and plots hold the change.
// Deleting a run in progress (Delete, Clear) stops its source.
#include <QObject>
#include <map>
#include <vector>

#include "ui/sample_source.h"

namespace smc::ui {

class PlotPanels;
class RunListModel;

class RunFeed : public QObject {
  Q_OBJECT
 public:
  /// plots may be null (no GUI: the run list only).
  RunFeed(RunListModel& runs, PlotPanels* plots, QObject* parent = nullptr);

  /// Connects the source's runBegun / samplesArrived / runEnded to begin / append / end. Connect a
  /// source's other listeners after this call: they then see the run list already updated.
  void add_source(SampleSource* source);
  /// The id of the source's run in progress, -1 if none (or it was deleted).
  int run_of(const SampleSource* source) const;
  RunListModel& runs() { return runs_; }

  /// A new run of `source` (any run of it still in progress is left as it is). Returns its id.
  int begin(SampleSource* source, RunStart start);
  void append(SampleSource* source, const std::vector<model::Sample>& batch);
  void end(SampleSource* source, const RunEnd& end);

 signals:
  void runBegun(smc::ui::SampleSource* source, int id);
  void samplesAdded(smc::ui::SampleSource* source, int id, const std::vector<smc::model::Sample>& batch);
  void runEnded(smc::ui::SampleSource* source, int id, const smc::ui::RunEnd& end);

 private:
  void follow(const Run& r);

  RunListModel& runs_;
  PlotPanels* plots_;
  std::map<const SampleSource*, int> current_;  ///< source -> its run in progress
};

}  // namespace smc::ui
