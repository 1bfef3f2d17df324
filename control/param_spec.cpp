#include "control/param_spec.h"

#include <cmath>
#include <cstdio>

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

char* format_range(const ParamSpec& spec, char* buf, std::size_t size) noexcept {
  if (size == 0) return buf;
  char lo[32];
  char hi[32];
  std::snprintf(lo, sizeof lo, "%g", spec.min_value);
  if (std::isinf(spec.max_value))
    std::snprintf(hi, sizeof hi, "%s", "inf");
  else
    std::snprintf(hi, sizeof hi, "%g", spec.max_value);
  std::snprintf(buf, size, "%c%s, %s%c %s%s", spec.min_inclusive ? '[' : '(', lo, hi,
                spec.max_inclusive ? ']' : ')', spec.unit, spec.integer ? ", whole numbers" : "");
  return buf;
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
