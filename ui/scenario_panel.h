#pragma once
// The scenario dock: controller, generated gain editor with inline validation, the super-twisting
// gain-condition indicator (eq. 8), load condition with the DC amplitude, friction, reference and
// its parameters, rates, run length, "reset to paper values". The panel owns the edited Scenario;
// changed() fires on every edit (a keystroke too: validation, actions); committed() when an edit is
// complete (Return or leaving a changed field, a slider move, a choice, a loaded scenario): live
// re-simulation listens to that one. errors() lists why the scenario cannot run (empty: it can).
// The wheel never changes a value here unless its widget has the focus (WheelGuard).
#include <QWidget>

#include "model/scenario.h"

class QComboBox;
class QCheckBox;
class QLabel;
class QLineEdit;

namespace smc::ui {

class ParamForm;

class ScenarioPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ScenarioPanel(QWidget* parent = nullptr);

  model::Scenario scenario() const { return scenario_; }
  void setScenario(const model::Scenario& s);
  QStringList errors() const { return errors_; }
  bool valid() const { return errors_.isEmpty(); }

  ParamForm* gainEditor() const { return gains_; }
  QComboBox* controllerCombo() const { return controller_; }
  QLabel* messageLabel() const { return message_; }
  QLabel* gainConditionLabel() const { return condition_; }
  QLabel* gainConditionHelp() const { return condition_help_; }
  void resetToPaper();
  /// Puts a reference table into the scenario and selects the reference kind `table` (offered by
  /// the reference combo only while the scenario has a table).
  void setReferenceTable(model::OwnedReferenceTable table);
  QComboBox* referenceCombo() const { return reference_; }
  QComboBox* loadCombo() const { return load_; }

 signals:
  void changed();
  void committed();

 private:
  void on_edited();
  void refresh_filters();
  void refresh_condition();
  void refresh_reference_items();  ///< "table" listed exactly when the scenario has a table

  model::Scenario scenario_;
  QStringList errors_;
  QComboBox* controller_;
  ParamForm* gains_;
  QLabel* condition_;
  QLabel* condition_help_;
  QComboBox* load_;
  ParamForm* dc_amplitude_;
  QCheckBox* friction_;
  QComboBox* reference_;
  ParamForm* reference_form_;
  ParamForm* rates_;
  QLabel* message_;
  bool loading_ = false;
};

}  // namespace smc::ui
