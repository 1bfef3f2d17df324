#pragma once
// The Identify dock (issue 11 section 4): choose the identification tests and their parameters (a
// form generated from control/ident_sequence.h's table), the plant keys to fit (from the plant table;
// the keys the fit refuses are listed disabled with identify::check_fit_keys' reason) and the source
// (ui/ident_source.h): the embedded simulator, optionally on a hidden machine (group.key=value lines
// the fit does not see, as `smc-sim identify --run-tests --machine-set`), a folder of recordings
// (DIR/<test>/...), or a target once set_target_source() plugs one in. Run: the tests and the fit on
// a worker thread (ui/ident_runner.h) with progress per test and per fit iteration and Cancel, and
// turns from the Setup page to the Results page: the plot shows the chosen test's channel live as it
// runs (or as it is loaded), then measured against the identified plant's replay with the residual
// below it; the estimates with standard errors (correlations in their tooltips); the
// diff of the editor's plant and drive.est_* against the identified scenario
// (identify::identified_scenario on the editor's scenario). Accept puts that scenario into the
// editor through ScenarioPanel::setScenario (a committed edit: the window's Edit > Undo takes it
// back); "Tune on this model" emits tuneOn() with it (the window opens the Tune dock on it).
// With a target plugged in (the window plugs in the Target panel's ui/target_ident_source.h while it
// is connected with no hardware run), "Upload estimates to the target" writes the identified
// drive.est_* with read-back through set_estimate_uploader()'s function; the answer comes back
// through estimates_uploaded(). A source that records (the target) names its folder in the messages.
#include <QWidget>
#include <functional>
#include <map>
#include <memory>
#include <optional>

#include "ui/ident_runner.h"

class QCheckBox;
class QComboBox;
class QCustomPlot;
class QLabel;
class QLineEdit;
class QListWidget;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QStackedWidget;
class QTabWidget;
class QTableWidget;

namespace smc::ui {

class ParamForm;
class ScenarioPanel;

class IdentDock : public QWidget {
  Q_OBJECT
 public:
  enum class SourceKind { simulator = 0, folder = 1, target = 2 };
  /// Makes the target's source when Run is pressed (on the UI thread; its acquire() then runs on the
  /// worker); null with `why_not` set when no target can run the tests (not connected, ...).
  using TargetSourceFactory = std::function<std::shared_ptr<IdentSource>(QString& why_not)>;
  /// Starts writing a scenario's drive estimates to the target; false with `why_not` when it cannot.
  using EstimateUploader = std::function<bool(const model::Scenario& s, QString& why_not)>;

  explicit IdentDock(ScenarioPanel* editor, QWidget* parent = nullptr);

  void set_source(SourceKind kind);
  SourceKind source() const;
  void set_folder(const QString& dir);
  /// The hidden machine: group.key=value assignments (the simulator source).
  void set_hidden_machine(const QStringList& assignments);
  /// A null factory: no target (the "Target" choice is disabled; a run under way ends by itself).
  void set_target_source(TargetSourceFactory factory, const QString& label);
  bool has_target_source() const { return bool(target_factory_); }
  void set_estimate_uploader(EstimateUploader upload) {
    uploader_ = std::move(upload);
    update_buttons();
  }
  /// Uploads identified()'s estimates to the target: empty when the upload started, else why not.
  QString upload_estimates();
  /// The uploader's answer (shown in the message line).
  void estimates_uploaded(bool ok, const QString& message);

  void set_tests(const std::vector<control::IdentTest>& tests);
  std::vector<control::IdentTest> tests() const;
  ParamForm* testForm() const { return test_form_; }
  /// The tests' parameters as the form holds them (control::IdentParams, test = none).
  control::IdentParams test_params() const { return ident_; }
  void set_fit_keys(const QStringList& keys);  ///< "plant.R_r_Ohm", ...
  QStringList fit_keys() const;
  QListWidget* fitList() const { return fit_list_; }

  bool run();  ///< false (and the message says why) if the form is invalid or a run is under way
  void cancel() { runner_.cancel(); }
  IdentRunner& runner() { return runner_; }

  /// The editor's scenario with the identified plant and drive estimates (none before a fit).
  std::optional<model::Scenario> identified() const;
  QString accept();         ///< empty on success, else why not
  QString tune_on_model();  ///< emits tuneOn(identified()); empty on success

  void show_trace(int test_index, const QString& channel);  ///< what the plot shows
  QCustomPlot* plot() const { return plot_; }
  QTableWidget* estimatesTable() const { return estimates_; }
  QTableWidget* diffTable() const { return diff_; }
  QLabel* messageLabel() const { return message_; }
  QPushButton* uploadButton() const { return upload_; }
  QLabel* statusLabel() const { return status_; }
  QLabel* residualLabel() const { return residual_; }
  QProgressBar* progressBar() const { return progress_; }
  QTabWidget* pages() const { return pages_; }

 signals:
  void tuneOn(const model::Scenario& s);

 private:
  QWidget* build_source();
  QWidget* build_tests();
  QWidget* build_fit();
  QWidget* build_results();
  void refresh_test_rows();
  void refresh_default_fit();
  void on_progress();
  void on_finished();
  void refresh_plot();
  void refresh_estimates();
  void refresh_diff();
  void update_buttons();
  void set_message(const QString& text, bool error);
  std::variant<std::shared_ptr<IdentSource>, QString> make_source();

  ScenarioPanel* editor_;
  QTabWidget* pages_ = nullptr;  ///< Setup, Results
  QComboBox* source_ = nullptr;
  QStackedWidget* source_pages_ = nullptr;
  QPlainTextEdit* machine_ = nullptr;
  QLineEdit* folder_ = nullptr;
  QLabel* target_label_ = nullptr;
  TargetSourceFactory target_factory_;
  std::map<control::IdentTest, QCheckBox*> test_boxes_;
  ParamForm* test_form_ = nullptr;
  control::IdentParams ident_;
  QListWidget* fit_list_ = nullptr;
  bool fit_touched_ = false;  ///< the user picked keys: the test choice no longer changes them
  QSpinBox* iterations_ = nullptr;
  QPushButton *run_ = nullptr, *cancel_ = nullptr, *accept_ = nullptr, *tune_ = nullptr, *upload_ = nullptr;
  EstimateUploader uploader_;
  std::string recordings_dir_;  ///< of the source under way or last run (empty: it records nothing)
  QProgressBar* progress_ = nullptr;
  QLabel* status_ = nullptr;
  QLabel* message_ = nullptr;
  QComboBox* trace_test_ = nullptr;
  QComboBox* trace_channel_ = nullptr;
  QCustomPlot* plot_ = nullptr;
  QLabel* residual_ = nullptr;
  QTableWidget* estimates_ = nullptr;
  QLabel* notes_ = nullptr;
  QTableWidget* diff_ = nullptr;
  IdentRunner runner_;
  std::size_t followed_test_ = 0;  ///< the test the plot follows while the tests run
};

}  // namespace smc::ui
