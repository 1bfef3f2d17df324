#pragma once
// Editable parameters of a Scenario, generated from the parameter tables of control/ and model/
// (control::controller_gain_table() and friends): each row is the table's ParamSpec plus how to
// read and write the field in a Scenario. Nothing here lists a parameter by hand.
#include <QString>
#include <functional>
#include <span>
#include <vector>

#include "control/controller_params.h"
#include "control/param_spec.h"
#include "control/reference.h"
#include "model/scenario.h"

namespace smc::ui {

struct ParamRow {
  const control::ParamSpec* spec;
  std::function<double(const model::Scenario&)> get;
  std::function<void(model::Scenario&, double)> set;
};

template <typename S, typename V>
std::vector<ParamRow> rows_of(std::span<const control::FieldSpec<S, V>> table, S model::Scenario::*group) {
  std::vector<ParamRow> rows;
  for (const auto& r : table) {
    const auto field = r.field;
    rows.push_back({&r.spec,
                    [group, field](const model::Scenario& s) { return static_cast<double>(s.*group.*field); },
                    [group, field](model::Scenario& s, double v) { s.*group.*field = static_cast<V>(v); }});
  }
  return rows;
}

/// The rows of `rows` whose key is in `keys`, in that order.
std::vector<ParamRow> pick(const std::vector<ParamRow>& rows, std::initializer_list<const char*> keys);

/// Whether a reference parameter is used by the reference kind (ref_kind itself: no).
bool reference_field_applies(const char* key, control::ReferenceKind kind);

/// The paper's symbol as rich text, e.g. "beta_hosm" -> "&beta;<sub>hosm</sub>".
QString pretty_symbol(const char* symbol);
/// "help. Range (0, 1e4] 1/s. Key hosm_W."
QString param_tooltip(const control::ParamSpec& spec);
/// Parses a field's text in the C locale ("1e-3", "inf"); NaN when it is not a number; +-inf when
/// it is a number beyond the range of double ("1e400"). A decimal comma ("5,5") is refused in
/// every locale (files and the command line use the point; "1,000" would be ambiguous):
/// decimal_comma_hint() says what to type instead.
double parse_value(const QString& text);
/// For a text refused only for its decimal comma ("5,5"): "use a point as the decimal separator:
/// 5.5". Empty otherwise.
QString decimal_comma_hint(const QString& text);
/// The choices of an enumeration row (its names, with the help's words for each where the help has
/// "0: ...; 1: ...") or of a few-valued integer switch (from its help text alone): every value of
/// the range, in order. Empty when the parameter is neither (the editor then shows a text field).
struct ParamChoice {
  int value;
  QString text;  ///< "eq. 7 with the |u| > 1 clause ..." (the help's words for it)
};
std::vector<ParamChoice> param_choices(const control::ParamSpec& spec);
/// The text a field shows for a value (shortest round-trip form, "inf").
QString format_value(double v);

}  // namespace smc::ui
