#pragma once
// One row of a parameter table: the single definition of a parameter's key, symbol, unit,
// default, allowed range and help text. Tables of these drive validation, the CLI `--set`
// option, files, the GUI editor and the link protocol, so nothing is listed twice.
//
// A row may be an enumeration (`names` set): its values are 0 .. count-1 on the wire and in the
// struct, and files, the command line and the GUI use the names.
//
// Inputs: a candidate value. Output: a ParamCheck verdict; format_range() writes the allowed
// range as text into a caller-supplied buffer (no heap: this header is target code). format_range is
// defined in param_format.cpp, desktop only (snprintf): the firmware does not link it.
#include <cstddef>
#include <string_view>

namespace smc::control {

/// The names of an enumeration row's values, indexed by value (0 .. count-1).
struct ParamNames {
  const char* const* names;
  std::size_t count;
};

/// The name of value i; null past the end. The one index -> name lookup of every name list.
constexpr const char* name_at(const ParamNames& n, std::size_t i) noexcept {
  return i < n.count ? n.names[i] : nullptr;
}
/// The index of `name` (exact match); false when the list has no such name.
bool find_name(const ParamNames& n, std::string_view name, std::size_t& index) noexcept;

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
  const ParamNames* names =
      nullptr;  ///< an enumeration's names (integer, range 0 .. count-1); null: a number
};

// The `integer` column of a table row: true/false, or the ParamNames of an enumeration row.
constexpr bool param_integer(bool integer) noexcept {
  return integer;
}
constexpr bool param_integer(const ParamNames&) noexcept {
  return true;
}
constexpr const ParamNames* param_names(bool) noexcept {
  return nullptr;
}
constexpr const ParamNames* param_names(const ParamNames& names) noexcept {
  return &names;
}

/// The ParamSpec of one X-macro row (field, symbol, unit, default, min, max, min_inclusive,
/// max_inclusive, integer or names, help): every table builds its rows with it.
#define SMC_PARAM_SPEC(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help)              \
  ::smc::control::ParamSpec {                                                                \
#name, sym, unit, def, lo, hi, loinc, hiinc, ::smc::control::param_integer(integ), help, \
        ::smc::control::param_names(integ)                                                   \
  }

/// An enumeration row's value as its enum E: the value rounded down to an index, `fallback` when it
/// is not one of 0 .. count-1 (validation refuses those before a run). The one double -> enum step.
template <typename E, typename V>
constexpr E param_enum(V value, E fallback) noexcept {
  return value >= V(0) && value < V(256) && V(static_cast<int>(value)) == value
             ? static_cast<E>(static_cast<int>(value))
             : fallback;
}

/// The name of an enumeration row's value; null when the row has no names or the value is none.
const char* param_value_name(const ParamSpec& spec, double value) noexcept;

/// The value of a name of an enumeration row (exact match); false when the row has no such name.
bool parse_param_name(const ParamSpec& spec, const char* name, double& value) noexcept;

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
