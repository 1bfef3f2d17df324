#pragma once
// Generic helpers over a parameter table: a table is a span of control::FieldSpec<S, V>, each row
// a control::ParamSpec plus the member of S it describes. The table is the single definition;
// these helpers look keys up, set values with validation and list every violation.
#include <cmath>
#include <cstdio>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "control/param_spec.h"

namespace smc::model {

using control::FieldSpec;

/// "R_s_Ohm (Rs) = -1 is below the allowed range (0, 100] Ohm"
inline std::string param_error_message(const control::ParamSpec& spec, double value,
                                       control::ParamCheck check) {
  char range[96];
  control::format_range(spec, range, sizeof range);
  char head[160];
  std::snprintf(head, sizeof head, "%s (%s) = %g ", spec.key, spec.symbol, value);
  return std::string(head) + control::describe(check) + " " + range;
}

template <typename S, typename V>
const FieldSpec<S, V>* find_param(std::span<const FieldSpec<S, V>> table, std::string_view key) {
  for (const auto& row : table)
    if (key == row.spec.key || key == row.spec.symbol) return &row;
  return nullptr;
}

/// Every out-of-range value of `s`, one message each (empty: valid).
template <typename S, typename V>
std::vector<std::string> validate_params(std::span<const FieldSpec<S, V>> table, const S& s) {
  std::vector<std::string> errors;
  for (const auto& row : table) {
    const double v = static_cast<double>(s.*row.field);
    const auto check = control::check_param(row.spec, v);
    if (check != control::ParamCheck::ok) errors.push_back(param_error_message(row.spec, v, check));
  }
  return errors;
}

/// Sets `key` to `value` if the key exists and the value is in range; otherwise returns why not
/// and leaves `s` unchanged.
template <typename S, typename V>
std::optional<std::string> set_param(std::span<const FieldSpec<S, V>> table, S& s, std::string_view key,
                                     double value) {
  const auto* row = find_param(table, key);
  if (row == nullptr) return "unknown parameter '" + std::string(key) + "'";
  const auto check = control::check_param(row->spec, value);
  if (check != control::ParamCheck::ok) return param_error_message(row->spec, value, check);
  s.*(row->field) = static_cast<V>(value);
  return std::nullopt;
}

/// A struct whose every field holds its table default.
template <typename S, typename V>
S defaults_from(std::span<const FieldSpec<S, V>> table) {
  S s{};
  for (const auto& row : table) s.*(row.field) = static_cast<V>(row.spec.default_value);
  return s;
}

}  // namespace smc::model
