#pragma once
// A form generated from parameter rows (param_rows.h): for each row the paper's symbol, a text
// field, the unit; tooltip = help text, range and key. Every edit is checked with
// control::check_param; an invalid field turns red and error() names the parameter and its range.
// The gain editor, the reference and the rates editors are instances of this one widget.
#include <QWidget>
#include <functional>
#include <vector>

#include "ui/param_rows.h"

class QLineEdit;
class QLabel;
class QGridLayout;

namespace smc::ui {

class ParamForm : public QWidget {
  Q_OBJECT
 public:
  explicit ParamForm(std::vector<ParamRow> rows, QWidget* parent = nullptr);

  /// Shows the values of `s` (clears any pending invalid text).
  void load(const model::Scenario& s);
  /// Writes every valid, shown field into `s`.
  void apply(model::Scenario& s) const;
  /// Shows only the rows for which `shown(key)` is true (hidden rows are not validated).
  void filter(const std::function<bool(const char* key)>& shown);
  /// Messages of the invalid shown fields, e.g. "hosm_W (W) = -1 is below the allowed range (0, 10000] 1/s".
  QStringList errors() const;
  QLineEdit* field(const char* key) const;

 signals:
  void edited();  ///< a field's text changed (valid or not)

 private:
  struct Item {
    ParamRow row;
    QLabel* symbol;
    QLineEdit* edit;
    QLabel* unit;
    bool shown = true;
  };
  QString check(const Item& it) const;  ///< empty when valid
  void refresh_style(Item& it);
  std::vector<Item> items_;
};

}  // namespace smc::ui
