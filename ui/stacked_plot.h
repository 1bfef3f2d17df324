#pragma once
// A QCustomPlot with panels stacked vertically over one time axis. Each panel holds traces
// (a Sample field each); each run gets one graph per trace, in the run's colour, the trace's pen
// style telling traces of one run apart. Samples are appended in bulk; the caller replots
// (queued) once per frame. A graph holds at most max_points_per_graph() points: every sample of a
// short run, a min/max envelope of a long one (ui/decimation.h). Zoom and pan by wheel and drag;
// with an axis selected, only along it.
// Legends: one per panel, one entry per run (its colour; names elided to kLegendWidth_px) and, in
// a panel with several traces, one grey entry per trace for its line style - not one per run and
// trace. Entries fill rows of up to kLegendColumns, as many as the panel's width holds, so a
// legend grows sideways before it grows down into the data.
// The right-click menu moves the legends to a corner or hides them, autoscales, copies the image.
// Live runs (auto re-run's, replaced at each edit) are drawn on a layer of their own, buffered
// apart from the other runs', with the legends on another: when only a live run changed and no
// axis moved, queue_replot() redraws just those two layers over the other runs' cached picture
// instead of every graph (a full replot with 8 paper runs draws 42 graphs).
#include <qcustomplot.h>
#include <QMenu>
#include <map>
#include <vector>

#include "model/sample.h"
#include "ui/decimation.h"
#include "ui/display_units.h"

namespace smc::ui {

struct TraceDef {
  QString label;  ///< rich names are not supported by QCustomPlot legends: plain text
  double model::Sample::*field;
  Qt::PenStyle style = Qt::SolidLine;
};
struct PanelDef {
  QString y_label;
  std::vector<TraceDef> traces;
};

class StackedPlot : public QCustomPlot {
  Q_OBJECT
 public:
  StackedPlot(std::vector<PanelDef> panels, QWidget* parent = nullptr);

  /// live: on the live layer (see above); set_run_live() moves a run there or back.
  void add_run(int id, const QString& name, const QColor& colour, bool live = false);
  void set_run_live(int id, bool live);
  void remove_run(int id);
  void set_run_visible(int id, bool visible);
  void rename_run(int id, const QString& name);
  /// A baseline is drawn with diamonds along its lines (a marker every kBaselineMarkerSkip samples:
  /// cheap, unlike a wider pen, see add_run) and "(baseline)" in its legend entries.
  void set_run_baseline(int id, bool baseline);
  static constexpr int kBaselineMarkerSkip = 250;
  static constexpr int kLegendColumns = 4;
  static constexpr int kLegendWidth_px = 170;

  enum class LegendPlace { top_right, top_left, bottom_left, bottom_right, hidden };
  void set_legend_place(LegendPlace p);
  LegendPlace legend_place() const { return legend_place_; }
  QCPLegend* panel_legend(int k) const { return legends_[static_cast<std::size_t>(k)]; }
  /// The right-click menu (the caller owns it): legend places, autoscale, copy image.
  QMenu* make_context_menu();
  void append(int id, const std::vector<model::Sample>& batch);

  int panel_count() const { return static_cast<int>(panels_.size()); }
  QCPAxisRect* panel(int k) const { return rects_[static_cast<std::size_t>(k)]; }
  /// The graphs of a run in panel k (one per trace), empty if the run is unknown.
  std::vector<QCPGraph*> graphs(int id, int k) const;
  const std::vector<PanelDef>& panel_defs() const { return panels_; }
  /// For runs added after the call (tests use small bounds); at least MinMaxSeries::kMinMaxPoints.
  void set_max_points_per_graph(std::size_t n) { max_points_ = n; }
  std::size_t max_points_per_graph() const { return max_points_; }

  void set_x_range(const QCPRange& r);
  QCPRange x_range() const { return rects_.front()->axis(QCPAxis::atBottom)->range(); }
  void autoscale_y();
  /// Draws a band |y| <= half_width in panel k (the boundary layer +-phi).
  void set_band(int k, double half_width);
  /// Cursor lines at t_a, t_b in every panel (NaN hides a cursor).
  void set_cursors(double t_a, double t_b);
  /// The y axes' labels and tick values in display units (the data stays SI; ui/display_units.h).
  void set_display_units(const DisplayUnits& units);

  /// A queued replot: of the live and legend layers only when nothing else changed since the last
  /// full replot (no other run, item or axis range), else of everything (rpQueuedReplot).
  void queue_replot();
  /// Does a queued replot of the live layers now (the end of a run: before the window repaints).
  void flush_replot();
  int full_replots() const { return full_replots_; }  ///< counts, for tests and the benchmark
  int live_replots() const { return live_replots_; }

 signals:
  void xRangeChanged(const QCPRange& r);
  void cursorClicked(int which, double t);  ///< Ctrl+click: A (0), Shift+click: B (1)

 protected:
  void updateLayout() override;  ///< then fits the legends' columns to the panels' widths

 private:
  bool fit_legends();
  void on_selection();
  void touched(int id);  ///< a change of run id: the live layer's or everything's
  std::vector<QCPRange> view() const;
  bool replot_live_layers();  ///< false: it takes a full replot
  bool only_live() const;     ///< only live runs changed since the last full replot
  QCPLayer* live_layer_ = nullptr;
  std::map<int, bool> live_;
  bool full_pending_ = true;  ///< something other than a live run changed since the last full replot
  bool live_dirty_ = false;   ///< a live run changed since the last replot
  bool partial_ = false;      ///< in replot_live_layers()
  bool partial_queued_ = false;
  std::vector<QCPRange> drawn_view_;  ///< the axes' ranges at the last full replot
  QSize drawn_size_;
  int full_replots_ = 0, live_replots_ = 0;
  std::vector<PanelDef> panels_;
  std::vector<QCPAxisRect*> rects_;
  std::vector<QCPLegend*> legends_;  ///< one per panel, inside it
  QString graph_name(int id, std::size_t panel, std::size_t trace) const;
  std::map<int, std::vector<std::vector<QCPGraph*>>> graphs_;  ///< run -> panel -> traces
  std::map<int, QString> names_;
  std::map<int, bool> baseline_;
  LegendPlace legend_place_ = LegendPlace::top_right;
  std::map<int, std::vector<MinMaxSeries>> series_;  ///< run -> the graphs' series, panel-major
  std::size_t max_points_ = MinMaxSeries::kMaxPoints;
  std::vector<QCPItemStraightLine*> cursor_a_, cursor_b_;
  QCPItemRect* band_ = nullptr;
  bool syncing_ = false;
};

}  // namespace smc::ui
