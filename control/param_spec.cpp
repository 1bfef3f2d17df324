#include "control/param_spec.h"

#include <cmath>
#include <cstring>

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

const char* param_value_name(const ParamSpec& spec, double value) noexcept {
  if (spec.names == nullptr || !(value >= 0.0) || std::floor(value) != value) return nullptr;
  const auto i = static_cast<std::size_t>(value);
  return i < spec.names->count ? spec.names->names[i] : nullptr;
}

bool parse_param_name(const ParamSpec& spec, const char* name, double& value) noexcept {
  if (spec.names == nullptr || name == nullptr) return false;
  for (std::size_t i = 0; i < spec.names->count; ++i)
    if (std::strcmp(spec.names->names[i], name) == 0) {
      value = static_cast<double>(i);
      return true;
    }
  return false;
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
