#pragma once
// The plot area: tabs of figures over one synchronised time axis.
//   "Errors and control" - four stacked panels: position error, speed error, control current
//                          (i*_qse solid, measured i_qse dashed), sliding variable s with the +-phi band
//   "References"         - theta_ref / theta, omega_ref / omega
//   "Phase portrait"     - (s, ds/dt), as in the paper's Fig. 2
//   "Friction"           - the friction torque terms (Fig. 10)
//   "Currents and flux"  - stator currents i_ds, i_qs (stationary frame) and rotor flux |psi_r|
//   "Side by side"       - one small plot per run for a chosen trace, each on its own scale
//                          (ui/small_multiples.h; add_side_by_side)
// Runs are overlaid; replots are queued (one per frame) and only the figure on screen (the current
// tab) is drawn: a hidden figure is marked stale and autoscaled / replotted when its tab is shown
// (each figure redraws every run: drawing all five cost five times the frame). "freeze" keeps the
// view still while data keeps arriving.
#include <QTabWidget>
#include <map>

class QLabel;

namespace smc::ui {
class RunListModel;
class SmallMultiples;
}  // namespace smc::ui

#include "ui/stacked_plot.h"

namespace smc::ui {

class PlotPanels : public QTabWidget {
  Q_OBJECT
 public:
  explicit PlotPanels(QWidget* parent = nullptr);

  /// live: auto re-run's live run (drawn on the figures' live layer, StackedPlot).
  void add_run(int id, const QString& name, const QColor& colour, bool live = false);
  /// The "Side by side" tab over these runs (the last tab: saved sessions' tab numbers stay).
  void add_side_by_side(const RunListModel& runs);
  SmallMultiples* side_by_side() const { return side_; }
  void set_run_live(int id, bool live);
  void remove_run(int id);
  void set_run_visible(int id, bool visible);  ///< a change rescales y (unless frozen)
  void rename_run(int id, const QString& name);
  void set_run_baseline(int id, bool baseline);  ///< drawn with markers (StackedPlot::set_run_baseline)
  void append(int id, const std::vector<model::Sample>& batch);
  void clear();

  void set_phi(double phi_rad_per_s) { main_->set_band(3, phi_rad_per_s); }
  /// Every figure's axes in display units (ui/display_units.h); the time axis stays in s.
  void set_display_units(const DisplayUnits& units);
  void set_cursors(double t_a, double t_b);
  void set_frozen(bool frozen) { frozen_ = frozen; }
  bool frozen() const { return frozen_; }
  /// Follows the data unless frozen: x over [t_lo, t_hi], y autoscaled. Then one queued replot.
  void follow(double t_lo, double t_hi);
  void autoscale();      ///< every figure, now
  void replot_queued();  ///< the current tab's figure; the others when shown
  void flush_replots();  ///< a queued replot of the live run's layers now (StackedPlot::flush_replot)
  /// Holds replots (they are remembered, not drawn) until release_replots(): a live re-run keeps
  /// the previous live run's picture until its own samples arrive, instead of drawing the figure
  /// once more without it in the middle of the edit -> replot path.
  void hold_replots() { held_ = true; }
  void release_replots();
  /// Brings every figure up to date now (autoscale unless frozen, immediate replot): before
  /// exports and screenshots of figures that may be hidden.
  void refresh_all();

  /// A message over the top of the figures, under the tabs (the stale mark of auto re-run); empty
  /// text hides it. An overlay: showing or hiding it neither moves nor resizes a figure (a label in
  /// a layout above them resized them, which redrew every graph twice per live edit).
  void show_banner(const QString& text);
  QLabel* banner() const { return banner_; }

  StackedPlot* main_figure() const { return main_; }
  std::vector<StackedPlot*> time_figures() const { return figures_; }
  QCustomPlot* phase_figure() const { return phase_; }
  QCustomPlot* current_plot() const;
  /// Points of run `id` in the phase portrait.
  int phase_points(int id) const;
  static std::vector<TraceDef> main_traces();

 protected:
  void resizeEvent(QResizeEvent* e) override;

 private:
  void place_banner();
  void runs_changed();  ///< the side-by-side figure is rebuilt when shown
  QLabel* banner_ = nullptr;
  SmallMultiples* side_ = nullptr;
  bool side_queued_ = false;
  StackedPlot* main_;
  std::vector<StackedPlot*> figures_;
  QCustomPlot* phase_;
  struct PhaseRun {
    QCPCurve* curve;
    double t_prev, s_prev;
    bool has_prev;
  };
  std::map<int, PhaseRun> phase_runs_;
  std::map<int, QString> names_;  ///< the legend name each run was last given
  void on_tab_shown();
  /// y autoscale of the figure on screen now; the others are marked to autoscale when shown.
  void fit_y_shown_mark_others();
  std::vector<QCustomPlot*> all_plots() const;
  std::map<QCustomPlot*, bool> stale_;  ///< hidden figure -> needs a replot (true: and a y autoscale)
  bool frozen_ = false;
  bool held_ = false;
  bool held_pending_ = false;
  double t_lo_ = 0, t_hi_ = 1;
};

}  // namespace smc::ui
