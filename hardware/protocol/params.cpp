#include "hardware/protocol/params.h"

#include <cstring>
#include <span>
#include <string_view>

namespace smc::protocol {

namespace {

// One generic path per table type: the FieldSpec rows bind each row to its struct member.
template <typename S>
ParamStatus read_row(std::span<const control::FieldSpec<S, control::real_t>> table, const S& s,
                     std::uint16_t row, double& value) noexcept {
  if (row >= table.size()) return ParamStatus::unknown_row;
  value = static_cast<double>(s.*(table[row].field));
  return ParamStatus::ok;
}

template <typename S>
ParamStatus write_row(std::span<const control::FieldSpec<S, control::real_t>> table, S& s, std::uint16_t row,
                      double value) noexcept {
  if (row >= table.size()) return ParamStatus::unknown_row;
  const ParamStatus status = to_param_status(control::check_param(table[row].spec, value));
  if (status == ParamStatus::ok) s.*(table[row].field) = static_cast<control::real_t>(value);
  return status;
}

template <typename S>
const control::ParamSpec* spec_of(std::span<const control::FieldSpec<S, control::real_t>> table,
                                  std::uint16_t row) noexcept {
  return row < table.size() ? &table[row].spec : nullptr;
}

}  // namespace

const char* describe(ParamStatus status) noexcept {
  switch (status) {
    case ParamStatus::ok:
      return "ok";
    case ParamStatus::unknown_table:
      return "unknown parameter table";
    case ParamStatus::unknown_row:
      return "unknown parameter row";
    case ParamStatus::not_a_number:
      return "is not a number";
    case ParamStatus::below_min:
      return "is below the minimum";
    case ParamStatus::above_max:
      return "is above the maximum";
    case ParamStatus::not_integer:
      return "is not a whole number";
    case ParamStatus::busy:
      return "cannot be changed now";
    case ParamStatus::read_only:
      return "is fixed by the target";
  }
  return "?";
}

ParamStatus to_param_status(control::ParamCheck check) noexcept {
  switch (check) {
    case control::ParamCheck::ok:
      return ParamStatus::ok;
    case control::ParamCheck::not_a_number:
      return ParamStatus::not_a_number;
    case control::ParamCheck::below_min:
      return ParamStatus::below_min;
    case control::ParamCheck::above_max:
      return ParamStatus::above_max;
    case control::ParamCheck::not_integer:
      return ParamStatus::not_integer;
  }
  return ParamStatus::not_a_number;
}

const char* param_table_name(ParamTable table) noexcept {
  switch (table) {
    case ParamTable::controller_gains:
      return "controller_gains";
    case ParamTable::drive:
      return "drive";
    case ParamTable::reference:
      return "reference";
    case ParamTable::ident:
      return "ident";
    case ParamTable::excite:
      return "excite";
  }
  return "?";
}

std::size_t param_table_size(ParamTable table) noexcept {
  switch (table) {
    case ParamTable::controller_gains:
      return control::controller_gain_table().size();
    case ParamTable::drive:
      return control::drive_param_table().size();
    case ParamTable::reference:
      return control::reference_param_table().size();
    case ParamTable::ident:
      return control::ident_param_table().size();
    case ParamTable::excite:
      return control::excite_param_table().size();
  }
  return 0;
}

const control::ParamSpec* param_spec(ParamId id) noexcept {
  switch (id.table) {
    case ParamTable::controller_gains:
      return spec_of(control::controller_gain_table(), id.row);
    case ParamTable::drive:
      return spec_of(control::drive_param_table(), id.row);
    case ParamTable::reference:
      return spec_of(control::reference_param_table(), id.row);
    case ParamTable::ident:
      return spec_of(control::ident_param_table(), id.row);
    case ParamTable::excite:
      return spec_of(control::excite_param_table(), id.row);
  }
  return nullptr;
}

namespace {

// The table a scenario group names ("gains" is the controller gains' group in scenario files).
bool table_of_group(std::string_view group, ParamTable& table) noexcept {
  if (group == "gains" || group == "controller_gains") {
    table = ParamTable::controller_gains;
    return true;
  }
  for (std::uint8_t t = 1; t < kParamTableCount; ++t)
    if (group == param_table_name(static_cast<ParamTable>(t))) {
      table = static_cast<ParamTable>(t);
      return true;
    }
  return false;
}

}  // namespace

bool find_param(const char* key, ParamId& id) noexcept {
  if (key == nullptr) return false;
  std::string_view k(key);
  std::uint8_t first = 0, last = kParamTableCount;  // the tables searched: [first, last)
  if (const auto dot = k.find('.'); dot != std::string_view::npos) {
    ParamTable table{};
    // Not substr(): it may throw, and target code has no exceptions.
    if (!table_of_group(std::string_view(k.data(), dot), table)) return false;
    first = static_cast<std::uint8_t>(table);
    last = static_cast<std::uint8_t>(first + 1);
    k = std::string_view(k.data() + dot + 1, k.size() - dot - 1);
  }
  for (std::uint8_t t = first; t < last; ++t) {
    const auto table = static_cast<ParamTable>(t);
    const std::size_t rows = param_table_size(table);  // 0 for an unassigned id
    for (std::size_t r = 0; r < rows; ++r) {
      const ParamId candidate{table, static_cast<std::uint16_t>(r)};
      if (k == param_spec(candidate)->key) {
        id = candidate;
        return true;
      }
    }
  }
  return false;
}

ParamStatus read_param(const ParamSet& set, ParamId id, double& value) noexcept {
  switch (id.table) {
    case ParamTable::controller_gains:
      return read_row(control::controller_gain_table(), set.gains, id.row, value);
    case ParamTable::drive:
      return read_row(control::drive_param_table(), set.drive, id.row, value);
    case ParamTable::reference:
      return read_row(control::reference_param_table(), set.reference, id.row, value);
    case ParamTable::ident:
      return read_row(control::ident_param_table(), set.ident, id.row, value);
    case ParamTable::excite:
      return read_row(control::excite_param_table(), set.excite, id.row, value);
  }
  return ParamStatus::unknown_table;
}

ParamStatus write_param(ParamSet& set, ParamId id, double value) noexcept {
  switch (id.table) {
    case ParamTable::controller_gains:
      return write_row(control::controller_gain_table(), set.gains, id.row, value);
    case ParamTable::drive:
      return write_row(control::drive_param_table(), set.drive, id.row, value);
    case ParamTable::reference:
      return write_row(control::reference_param_table(), set.reference, id.row, value);
    case ParamTable::ident:
      return write_row(control::ident_param_table(), set.ident, id.row, value);
    case ParamTable::excite:
      return write_row(control::excite_param_table(), set.excite, id.row, value);
  }
  return ParamStatus::unknown_table;
}

}  // namespace smc::protocol
