#pragma once
// The Tune panel (issue 12 section 4): a tuning preset of resources/tunes (ui/presets.h) with its
// gains and bounds editable, the evaluation budget; run on worker threads (ui/tune_runner.h); the best
// cost against evaluations, live; the best gains so far; "Apply to the gain editor", which puts them
// (and the spec's controller) into the scenario editor through ScenarioPanel::setScenario, each value
// range-checked by model::set_scenario_value like any typed gain.
//
// The definition is the preset's tuning spec document (model/tune_spec.h) with the form's gains and
// budget, read by model::tune_spec_from_json: the CLI's reader and its messages ("gains[1].max ...").
#include <QWidget>
#include <nlohmann/json.hpp>
#include <variant>

#include "ui/tune_runner.h"

class QComboBox;
class QCustomPlot;
class QLabel;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace smc::ui {

class ScenarioPanel;

class TuneDock : public QWidget {
  Q_OBJECT
 public:
  explicit TuneDock(ScenarioPanel* editor, QWidget* parent = nullptr);

  bool select_preset(const QString& name);  ///< a file of resources/tunes without .json
  /// Replaces the form by `doc` (its relative scenario path taken from base_dir).
  void set_spec_document(const nlohmann::json& doc, const QString& base_dir = {});
  nlohmann::json spec_document() const;
  std::variant<model::TuneSpec, std::string> build_spec() const;
  /// Tunes on `s` in place of the preset's scenario (any preset, until cleared; the Identify dock's
  /// "Tune on this model"); `label` says where it comes from. clear_base_scenario(): the preset's again.
  void set_base_scenario(const model::Scenario& s, const QString& label);
  void clear_base_scenario();
  bool has_base_scenario() const { return !base_override_.is_null(); }
  void set_jobs(unsigned jobs) { jobs_ = jobs; }

  bool run();  ///< false (and the message says why) if the spec is invalid or a tuning runs
  void cancel() { runner_.cancel(); }
  /// The best gains so far into the editor; empty on success, else why not.
  QString apply_best();
  /// The best gains so far (empty before the first generation).
  std::vector<double> best_gains() const;

  TuneRunner& runner() { return runner_; }
  QCustomPlot* plot() const { return plot_; }
  QLabel* messageLabel() const { return message_; }
  QLabel* bestLabel() const { return best_; }

 private:
  void on_preset_changed();
  void on_progress();
  void on_finished();
  void update_buttons();
  void set_message(const QString& text, bool error);

  ScenarioPanel* editor_;
  QComboBox* preset_;
  QTableWidget* gains_;
  QSpinBox* budget_;
  QPushButton *run_, *cancel_, *apply_;
  QLabel* status_;
  QLabel* best_;
  QLabel* message_;
  QLabel* base_label_;
  QPushButton* base_clear_;
  QCustomPlot* plot_;
  TuneRunner runner_;
  nlohmann::json doc_;            ///< the preset's document (the form replaces its gains and budget)
  nlohmann::json base_override_;  ///< a scenario document in place of the preset's "scenario", or null
  QString base_dir_;
  unsigned jobs_ = 0;
};

}  // namespace smc::ui
