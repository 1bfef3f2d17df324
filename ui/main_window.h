#pragma once
// The workbench main window: the scenario dock, the plots, the run list, the metrics table, the
// cursor readout; the toolbar (Run F5, Stop Esc / Shift+F5, Pause/Resume F6, Run all Ctrl+F5,
// pacing, Clear, auto re-run, freeze, autoscale); exports and sessions; the status bar.
// Every run comes from a SampleSource (ui/sample_source.h) through the one RunFeed (ui/run_feed.h):
// the simulation (SimWorker, a worker thread), the Target dock's hardware runs (TargetPanel), and
// recordings opened with File > Open recording... or dropped on the window (RecordingSource). The
// simulations are queued by SimQueue (ui/sim_queue.h); this window wires them to the editor, the
// toolbar and the status bar.
#include <QMainWindow>

#include "ui/display_units.h"
#include "ui/exporter.h"
#include "ui/run_list_model.h"
#include "ui/session_io.h"
#include "ui/sim_queue.h"

class QAction;
class QComboBox;
class QLabel;
class QTableView;
class QUndoStack;

namespace smc::ui {

class ScenarioPanel;
class PlotPanels;
class MetricsTable;
class CursorPanel;
class TargetPanel;
class SpectrumView;
class FreqResponseView;
class RunFeed;
class RecordingSource;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  /// use_settings: restore and save layout, recent files and preferences with QSettings.
  explicit MainWindow(bool use_settings = true, QWidget* parent = nullptr);
  ~MainWindow() override;

  ScenarioPanel* scenarioPanel() const { return panel_; }
  PlotPanels* plots() const { return plots_; }
  /// Shown over the plots while the live run no longer matches the editor (auto re-run).
  QLabel* staleBanner() const { return stale_banner_; }
  MetricsTable* metricsTable() const { return metrics_; }
  CursorPanel* cursorPanel() const { return cursors_; }
  TargetPanel* targetPanel() const { return target_; }
  QAction* targetAction() const { return target_action_; }  ///< shows / hides the Target dock
  RunListModel* runs() { return &runs_; }
  RunFeed* runFeed() const { return feed_; }  ///< the one path of every source into the run list
  SimWorker* simulation() { return &sims_->worker(); }
  QAction* runAction() const { return run_; }
  QAction* stopAction() const { return stop_; }
  QAction* pauseAction() const { return pause_; }
  QAction* runAllAction() const { return run_all_; }
  QAction* autoRerunAction() const { return auto_rerun_; }
  QAction* visibleRangeAction() const { return visible_range_; }
  QMenu* presetsMenu() const { return presets_menu_; }
  SpectrumView* spectrumView() const { return spectrum_; }
  FreqResponseView* freqResponseView() const { return freq_; }
  /// View > Units: angles in deg, speeds in rpm - in the plots, cursors, metrics, spectrum and CSV export.
  const DisplayUnits& displayUnits() const { return units_; }
  void set_display_units(const DisplayUnits& units);
  QAction* degreesAction() const { return degrees_; }
  QAction* rpmAction() const { return rpm_; }
  QMenu* helpMenu() const { return help_menu_; }
  /// Help > Keyboard shortcuts: every action's shortcut and the plots' mouse gestures, as text rows.
  QStringList shortcut_list() const;
  /// Help > About: version, Qt (built with / running), build type and compiler.
  QString about_text() const;
  /// What eq. 8's verdict means for a user (the Scenario dock's "What's this?" and Help).
  static QString eq8_explanation();
  void rebuild_presets_menu();  ///< lists resources/scenarios (ui/presets.h); one action per file
  bool running() const { return sims_->running(); }
  void set_pacing(Pacing p);
  Pacing pacing() const;

  /// Starts the panel's scenario (queued if a run is in progress). False if it is invalid.
  bool start_run();
  void stop_run();             ///< stops the current run and drops the queue
  bool run_all_controllers();  ///< false if the scenario is invalid
  /// Removes every run except pinned baselines; undoable (Edit > Undo), the status bar says how.
  void clear_runs();
  QUndoStack* undoStack() const { return undo_; }
  /// The editor's scenario as a scenario file (JSON, model::scenario_to_json). Empty on success.
  QString save_scenario_file(const QString& path);
  /// Puts the run's scenario (gains, load, reference, rates) into the editor. False: no such run.
  bool load_run_into_editor(int id);

  QString load_scenario_file(const QString& path);  ///< empty on success
  /// A hardware recording (CSV, hardware/telemetry_recorder.h) as a run, shown with the editor's
  /// scenario (ui/recording_source.h). Empty on success, else the reason.
  QString open_recording(const QString& path);
  /// A reference table (CSV, model::parse_reference_table_csv) into the scenario, reference kind
  /// `table` selected. Empty on success, else the reason (with the line).
  QString import_reference_csv(const QString& path);
  /// The run an export applies to: the selected one, else the most recent.
  int selected_run() const;
  QString export_csv(int id, const QString& path);
  QString export_mat(int id, const QString& path);
  QString export_plot(const QString& path);  ///< the current tab
  /// CSV and MAT of every finished run, the main figure as PNG, PDF and SVG, metrics.tsv.
  QString export_all(const QString& dir);
  Session session() const;
  QString save_session(const QString& path, bool with_data = true);
  QString open_session(const QString& path);
  QImage screenshot();

 signals:
  void runStarted(int id);
  void runFinished(int id);
  void idle();  ///< no run in progress and none queued

 protected:
  void closeEvent(QCloseEvent* e) override;
  void dragEnterEvent(QDragEnterEvent* e) override;  ///< accepts .csv files (recordings)
  void dropEvent(QDropEvent* e) override;

 private:
  void build_actions();
  void build_docks();
  void build_menus();
  void build_edit_menu();  ///< main_window_edit.cpp: undo / redo of gain edits and Clear
  void record_edit();      ///< a committed editor change -> an undo command
  void build_target();     ///< the Target dock, its menu and its wiring to the run list and plots
  /// main_window_analysis.cpp: the Spectrum and Frequency response docks, View > Units, the Help menu.
  void build_analysis();
  void build_sweep();  ///< main_window_sweep.cpp: the Sweep and Tune docks
  void start(const model::Scenario& s, bool live, const QString& name = {}, QColor colour = {});
  void on_finished(int id, const RunEnd& end);
  void on_scenario_changed();
  void on_scenario_committed();
  void refresh_stale();  ///< the banner over the plots and the live run's state
  void on_debounce();
  void update_actions();
  void update_status();
  void add_recent(const QString& path);
  void rebuild_recent_menu();
  void error(const QString& title, const QString& message);
  void save_settings();
  TimeRange export_range() const;

  bool use_settings_;
  ScenarioPanel* panel_;
  PlotPanels* plots_;
  QLabel* stale_banner_ = nullptr;
  RunListModel runs_;
  QTableView* run_view_ = nullptr;
  MetricsTable* metrics_ = nullptr;
  CursorPanel* cursors_ = nullptr;
  TargetPanel* target_ = nullptr;
  QAction* target_action_ = nullptr;
  RunFeed* feed_ = nullptr;
  SimQueue* sims_ = nullptr;
  RecordingSource* recordings_ = nullptr;
  QAction *run_, *stop_, *pause_, *run_all_, *clear_, *auto_rerun_, *freeze_, *autoscale_, *visible_range_;
  QAction* session_data_;
  QComboBox* pacing_;
  QMenu* recent_menu_ = nullptr;
  QMenu* presets_menu_ = nullptr;
  QStringList recent_;
  QLabel *st_state_, *st_sim_, *st_wall_, *st_rtf_;
  QTimer status_timer_;
  QTimer debounce_;
  bool quiet_ = false;  ///< no message boxes (automation / tests)

  friend class MainWindowTest;

 public:
  void set_quiet(bool q) { quiet_ = q; }
  QString last_error() const { return last_error_; }

 private:
  QString last_error_;
  SpectrumView* spectrum_ = nullptr;
  FreqResponseView* freq_ = nullptr;
  DisplayUnits units_;
  QAction* degrees_ = nullptr;
  QAction* rpm_ = nullptr;
  QMenu* help_menu_ = nullptr;
  QUndoStack* undo_ = nullptr;
  model::Scenario last_committed_;  ///< the editor's scenario at the last commit (undo's "before")
  bool applying_undo_ = false;
};

}  // namespace smc::ui
