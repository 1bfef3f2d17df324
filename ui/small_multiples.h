#pragma once
// "Runs side by side": small multiples, one small plot per visible run for one signal (a trace of
// the main figure, i*_qse by default), each with its own y axis, over the shared time axis. On the
// overlaid figure a chattering run (sgn's +-9 A band) sets the current axis the others are read
// on; here each run is read on its own scale.
//   input : the RunListModel's visible runs (their samples, names, colours), the traces offered
//   output: the figure; a grid of panels (as many columns as its width holds at ~320 px each),
//           each the run's trace (a MinMaxSeries: bounded points) autoscaled with 5 % margins,
//           the run's name in its colour in the corner
// Rebuilt only when shown (PlotPanels calls mark_dirty() on every change of the runs and
// rebuild_if_dirty() when its tab is on screen), so overlaying and live tuning pay nothing for it.
#include <qcustomplot.h>
#include <vector>

#include "ui/stacked_plot.h"

class QComboBox;

namespace smc::ui {

class RunListModel;

class SmallMultiples : public QCustomPlot {
  Q_OBJECT
 public:
  SmallMultiples(const RunListModel& runs, std::vector<TraceDef> traces, QWidget* parent = nullptr);

  void set_trace(int k);  ///< index into the traces; rebuilds
  int trace() const { return trace_; }
  QComboBox* traceCombo() const { return combo_; }
  void set_x_range(const QCPRange& r);
  void mark_dirty() { dirty_ = true; }
  bool dirty() const { return dirty_; }
  void rebuild_if_dirty();
  void rebuild();  ///< now, and replots
  int panel_count() const { return static_cast<int>(panels_.size()); }
  QCPAxisRect* panel(int k) const { return panels_[static_cast<std::size_t>(k)].rect; }
  int panel_run(int k) const { return panels_[static_cast<std::size_t>(k)].run; }  ///< its run id
  static constexpr int kPanelWidth_px = 320;

 signals:
  void xRangeChanged(const QCPRange& r);  ///< the user moved the time axis of a panel

 protected:
  void resizeEvent(QResizeEvent* e) override;  ///< re-flows the grid when its column count changes

 private:
  int columns_for(int n) const;
  struct Panel {
    int run;
    QCPAxisRect* rect;
  };
  const RunListModel& runs_;
  std::vector<TraceDef> traces_;
  int trace_ = 0;
  QComboBox* combo_;
  std::vector<Panel> panels_;
  QCPRange x_{0.0, 1.0};
  bool dirty_ = true;
  int columns_ = 0;
};

}  // namespace smc::ui
