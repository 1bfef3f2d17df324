// format_range: the allowed range of a parameter as text, for the desktop (CLI, GUI, host driver
// messages). Host only: it uses snprintf, which the firmware does not link (hardware/firmware/ leaves
// this file out; see control/sources.cmake).
#include <cmath>
#include <cstdio>
#include <cstring>

#include "control/param_spec.h"

namespace smc::control {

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
  if (spec.names != nullptr) {  // an enumeration: "[0, 1] -, whole numbers: 0 average, 1 pwm"
    std::size_t used = std::strlen(buf);
    for (std::size_t i = 0; i < spec.names->count && used + 1 < size; ++i) {
      std::snprintf(buf + used, size - used, "%s%zu %s", i == 0 ? ": " : ", ", i, spec.names->names[i]);
      used = std::strlen(buf);
    }
  }
  return buf;
}

}  // namespace smc::control
