#pragma once
// The Sweep dock (issue 12 section 4): a sweep defined in the workbench - axes over any scenario
// parameter (model/scenario_keys.h's table), their kind and settings, the controllers, draws and seed -
// or picked from the presets of resources/sweeps (ui/presets.h); run on worker threads (ui/sweep_runner.h)
// with a progress bar, its rate and Cancel; results drawn by ui/sweep_plots.h; a click on a point opens
// its run in the main plots (openRun: the point's scenario, simulated with samples by the window's
// queue, ui/sim_queue.h); "Save results..." writes the CLI's results.csv.
//
// The definition is a sweep spec document (model/sweep_spec.h) built from the form and read by
// model::sweep_spec_from_json_value, so the dock and `smc-sim sweep` share one reader and its messages
// (which name the key: "axes[1].count ..."). An axis' settings are the spec's own fields as name=value
// ("from=0.1 to=1 count=10", "min=0.5 max=2", "mean=1 sd=0.1 min=0.7 max=1.3", "values=1,2,5").
// Base: the editor's scenario (`editor_scenario`, asked at Run), or a preset's own base.
#include <QWidget>
#include <functional>
#include <nlohmann/json.hpp>
#include <variant>

#include "ui/sweep_runner.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QListWidget;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace smc::ui {

class SweepPlots;

class SweepDock : public QWidget {
  Q_OBJECT
 public:
  /// Above this many points the dock refuses (the rows are kept in memory): use `smc-sim sweep`.
  static constexpr std::size_t kMaxPoints = 200'000;

  explicit SweepDock(std::function<model::Scenario()> editor_scenario, QWidget* parent = nullptr);

  /// Picks preset `name` (a file of resources/sweeps without .json); false if there is none.
  bool select_preset(const QString& name);
  /// The form as a spec document (what Run reads).
  nlohmann::json spec_document() const;
  /// The form's spec, or the reader's message.
  std::variant<model::SweepSpec, std::string> build_spec() const;
  /// Replaces the form by `doc` (a spec document; its relative base path taken from base_dir).
  void set_spec_document(const nlohmann::json& doc, const QString& base_dir = {});
  void set_jobs(unsigned jobs) { jobs_ = jobs; }  ///< worker threads (0: every core)

  bool run();  ///< false (and the message says why) if the spec is invalid or a sweep runs
  void cancel();
  /// Writes results.csv (the rows so far); empty on success, else the reason.
  QString save_results(const QString& path) const;
  /// Opens point k's run (emits openRun); false if the point has no row or no valid scenario.
  bool open_point(std::size_t k);

  SweepRunner& runner() { return runner_; }
  SweepPlots* plots() const { return plots_; }
  QComboBox* metricBox() const { return metric_; }
  QComboBox* controllerBox() const { return plot_controller_; }
  QLabel* messageLabel() const { return message_; }
  QProgressBar* progressBar() const { return progress_; }
  QPushButton* cancelButton() const { return cancel_; }

 signals:
  /// A point's scenario to simulate with samples (name: "sweep NAME #k").
  void openRun(const smc::model::Scenario& s, const QString& name);

 private:
  void add_axis_row(const nlohmann::json& axis);
  void on_preset_changed();
  void on_kind_or_key_changed(int row);
  void on_rows_added();
  void on_finished(bool cancelled);
  void refresh_plots();
  void set_message(const QString& text, bool error);
  void update_buttons();

  std::function<model::Scenario()> editor_scenario_;
  QComboBox* preset_;
  QCheckBox* editor_base_;
  QListWidget* controllers_;
  QTableWidget* axes_;
  QSpinBox* draws_;
  QSpinBox* seed_;
  QPushButton *run_, *cancel_, *save_;
  QProgressBar* progress_;
  QLabel* rate_;
  QLabel* message_;
  QComboBox* metric_;
  QComboBox* plot_controller_;
  SweepPlots* plots_;
  SweepRunner runner_;
  nlohmann::json preset_base_;  ///< the preset's "base" (null: none picked)
  QString preset_dir_;
  QString preset_name_;
  unsigned jobs_ = 0;
};

}  // namespace smc::ui
