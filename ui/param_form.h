#pragma once
// A form generated from parameter rows (param_rows.h): for each row the paper's symbol, a text
// field, the unit; tooltip = help text, range and key. Every edit is checked with
// control::check_param; an invalid field turns red and error() names the parameter and its range.
// The gain editor, the reference and the rates editors are instances of this one widget.
// With sliders on (the gain editor), each non-integer row also has a QSlider that drags the value
// logarithmically over two decades around it (v/10 .. 10 v, clipped to the row's range; linear
// when the range allows no such span); the span is re-centred when a drag ends or the value is
// typed. A drag writes the field's text, so it is validated and applied like typing.
#include <QWidget>
#include <functional>
#include <vector>

#include "ui/param_rows.h"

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
  QLineEdit* field(const char* key) const;
  QSlider* slider(const char* key) const;  ///< null when the row has none

  static constexpr int kSliderSteps = 1000;
  /// The slider's span [lo, hi] for value v of a row, and whether it is logarithmic.
  struct Span {
    double lo, hi;
    bool log;
  };
  static Span slider_span(const control::ParamSpec& spec, double v);
  static double slider_value(const Span& s, int pos);  ///< rounded to 4 significant digits
  static int slider_position(const Span& s, double v);

 signals:
  void edited();  ///< a field's text changed (valid or not)

 private:
  struct Item {
    ParamRow row;
    QLabel* symbol;
    QLineEdit* edit;
    QLabel* unit;
    QSlider* slider = nullptr;
    Span span{0, 1, false};
    bool shown = true;
  };
  void sync_slider(Item& it, bool recentre);
  void on_slider(std::size_t k, int pos);
  QString check(const Item& it) const;  ///< empty when valid
  void refresh_style(Item& it);
  std::vector<Item> items_;
  bool from_slider_ = false;
};

}  // namespace smc::ui
