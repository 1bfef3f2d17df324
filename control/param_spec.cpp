#include "control/param_spec.h"

#include <cmath>

namespace smc::control {

ParamCheck check_param(const ParamSpec& spec, double value) noexcept {
  if (std::isnan(value)) return ParamCheck::not_a_number;
  if (std::isinf(value) && !(value > 0 && std::isinf(spec.max_value) && spec.max_inclusive))
    return value > 0 ? ParamCheck::above_max : ParamCheck::below_min;
  if (spec.min_inclusive ? value < spec.min_value : value <= spec.min_value) return ParamCheck::below_min;
  if (spec.max_inclusive ? value > spec.max_value : value >= spec.max_value) return ParamCheck::above_max;
  if (spec.integer && std::isfinite(value) && std::floor(value) != value) return ParamCheck::not_integer;
  return ParamCheck::ok;
}

bool find_name(const ParamNames& n, std::string_view name, std::size_t& index) noexcept {
  for (std::size_t i = 0; i < n.count; ++i)
    if (name == n.names[i]) {
      index = i;
      return true;
    }
  return false;
}

const char* param_value_name(const ParamSpec& spec, double value) noexcept {
  if (spec.names == nullptr || !(value >= 0.0) || std::floor(value) != value) return nullptr;
  return name_at(*spec.names, static_cast<std::size_t>(value));
}

bool parse_param_name(const ParamSpec& spec, const char* name, double& value) noexcept {
  std::size_t i = 0;
  if (spec.names == nullptr || name == nullptr || !find_name(*spec.names, name, i)) return false;
  value = static_cast<double>(i);
  return true;
}

const char* describe(ParamCheck check) noexcept {
  switch (check) {
    case ParamCheck::ok:
      return "is valid";
    case ParamCheck::not_a_number:
      return "is not a number";
    case ParamCheck::below_min:
      return "is below the allowed range";
    case ParamCheck::above_max:
      return "is above the allowed range";
    case ParamCheck::not_integer:
      return "must be a whole number";
  }
  return "is invalid";
}

}  // namespace smc::control
