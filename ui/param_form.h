#pragma once
// A form generated from parameter rows (param_rows.h): for each row the paper's symbol, an editor,
// the unit; tooltip = help text, range and key. The editor is a text field, or a list of choices
// for a switch whose help text names its values (param_choices(): "HOSM form"). Every edit is
// checked with control::check_param; an invalid field turns red and its message (the same text
// as its tooltip's first paragraph) is shown in a line under it; errors() names the parameter and
// its range. The gain editor, the reference and the rates editors are instances of this widget.
//
// Outputs: edited() on every change of a field's text (valid or not: for validation);
// committed() when a value is complete - Return or leaving a field whose text changed, a slider
// move, a choice picked. Live re-simulation listens to committed() only, so a partial entry
// ("1" on the way to "1e9") is never simulated.
//
// With sliders on (the gain editor), each non-integer row also has a QSlider over a fixed
// logarithmic span around the table's default (the centre tick): default / kSliderRatio ..
// default * kSliderRatio, clipped to the row's range (linear when the range allows no such span).
// The span moves only when a typed or loaded value lies outside it, so the knob's position says
// where the value is relative to the default. A drag writes the field's text.
#include <QWidget>
#include <functional>
#include <vector>

#include "ui/param_rows.h"

class QComboBox;
class QLineEdit;
class QLabel;
class QGridLayout;
class QSlider;

namespace smc::ui {

class ParamForm : public QWidget {
  Q_OBJECT
 public:
  explicit ParamForm(std::vector<ParamRow> rows, QWidget* parent = nullptr, bool sliders = false);

  /// Shows the values of `s` (clears any pending invalid text).
  void load(const model::Scenario& s);
  /// Writes every valid, shown field into `s`.
  void apply(model::Scenario& s) const;
  /// Shows only the rows for which `shown(key)` is true (hidden rows are not validated).
  void filter(const std::function<bool(const char* key)>& shown);
  /// Messages of the invalid shown fields, e.g. "hosm_W (W) = -1 is below the allowed range (0, 10000] 1/s".
  QStringList errors() const;
  QLineEdit* field(const char* key) const;   ///< null for a choice row
  QComboBox* choice(const char* key) const;  ///< null for a text row
  QSlider* slider(const char* key) const;    ///< null when the row has none
  QLabel* message(const char* key) const;    ///< the inline validation message under the row

  static constexpr int kSliderSteps = 1000;
  static constexpr double kSliderRatio = 5.0;  ///< span default/5 .. default*5 (1.4 decades)
  /// The slider's span [lo, hi] around value c of a row, and whether it is logarithmic.
  struct Span {
    double lo, hi;
    bool log;
  };
  static Span slider_span(const control::ParamSpec& spec, double c);
  static double slider_value(const Span& s, int pos);  ///< rounded to 4 significant digits
  static int slider_position(const Span& s, double v);

 signals:
  void edited();     ///< a field's text changed (valid or not)
  void committed();  ///< a complete value: Return / focus out after a change, a slider move, a choice

 private:
  struct Item {
    ParamRow row;
    QLabel* symbol = nullptr;
    QLineEdit* edit = nullptr;
    QComboBox* combo = nullptr;
    QLabel* unit = nullptr;
    QLabel* message = nullptr;
    QSlider* slider = nullptr;
    Span span{0, 1, false};
    bool shown = true;
    QString committed_text = {};
  };
  QString text_of(const Item& it) const;
  void sync_slider(Item& it);
  void on_slider(std::size_t k, int pos);
  void commit(Item& it);
  QString check(const Item& it) const;  ///< empty when valid
  void refresh_style(Item& it);
  const Item* find(const char* key) const;
  std::vector<Item> items_;
  bool from_slider_ = false;
};

}  // namespace smc::ui
