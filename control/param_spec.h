#pragma once
// One row of a parameter table: the single definition of a parameter's key, symbol, unit,
// default, allowed range and help text. Tables of these drive validation, the CLI `--set`
// option, files, the GUI editor and the link protocol, so nothing is listed twice.
//
// Inputs: a candidate value. Output: a ParamCheck verdict; format_range() writes the allowed
// range as text into a caller-supplied buffer (no heap: this header is target code). format_range is
// defined in param_format.cpp, desktop only (snprintf): the firmware does not link it.
#include <cstddef>

namespace smc::control {

struct ParamSpec {
  const char* key;     ///< stable identifier used in files, CLI and protocol, e.g. "R_s_Ohm"
  const char* symbol;  ///< as printed in the paper, e.g. "Rs"
  const char* unit;    ///< SI unit, "-" for dimensionless
  double default_value;
  double min_value;
  double max_value;
  bool min_inclusive;  ///< false: the value must be strictly above min_value
  bool max_inclusive;  ///< false: the value must be strictly below max_value (inf: unbounded)
  bool integer;        ///< the value must be a whole number (pole pairs, line counts, flags)
  const char* help;    ///< one sentence, names the equation where there is one
};

/// A table row bound to the field of struct S it describes (V: the field's scalar type).
template <typename S, typename V = double>
struct FieldSpec {
  ParamSpec spec;
  V S::*field;
};

enum class ParamCheck { ok, not_a_number, below_min, above_max, not_integer };

/// Checks `value` against the spec's range. Infinity is allowed only where max_value is
/// +inf and max_inclusive is true (e.g. Rc = inf: no core loss).
ParamCheck check_param(const ParamSpec& spec, double value) noexcept;

/// Writes e.g. "(0, 100] Ohm" into buf (always NUL-terminated); returns buf.
char* format_range(const ParamSpec& spec, char* buf, std::size_t size) noexcept;

/// A short reason for a failed check, e.g. "is below the minimum".
const char* describe(ParamCheck check) noexcept;

}  // namespace smc::control
