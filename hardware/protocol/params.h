#pragma once
// Parameter ids of the link protocol and their resolution against control/'s tables.
//
// A parameter is addressed by (table, row): the table is one of the target-side parameter
// tables and the row its index in that table's declaration order, so the id needs no list of its
// own and the schema hash (schema.h) guarantees both ends index the same rows. ParamSet is the
// target's complete writable state; write_param() validates a value against the row's range
// (control::check_param) and changes nothing on refusal.
#include <cstddef>
#include <cstdint>

#include "control/controller_params.h"
#include "control/drive_params.h"
#include "control/excitation.h"
#include "control/ident_sequence.h"
#include "control/param_spec.h"
#include "control/reference.h"

namespace smc::protocol {

enum class ParamTable : std::uint8_t {
  controller_gains = 0,  ///< control::controller_gain_table()
  drive = 1,             ///< control::drive_param_table()
  reference = 2,         ///< control::reference_param_table()
  ident = 3,             ///< control::ident_param_table(): an identification test (protocol 5)
  excite = 4,            ///< control::excite_param_table(): the frequency-response excitation (protocol 4)
};
inline constexpr std::size_t kParamTableCount = 5;

struct ParamId {
  ParamTable table = ParamTable::controller_gains;  ///< any byte on the wire; resolved by param_spec()
  std::uint16_t row = 0;
  friend constexpr bool operator==(const ParamId&, const ParamId&) = default;
};

/// The answer code of a parameter read or write.
enum class ParamStatus : std::uint8_t {
  ok = 0,
  unknown_table = 1,
  unknown_row = 2,
  not_a_number = 3,
  below_min = 4,
  above_max = 5,
  not_integer = 6,
  busy = 7,       ///< the target does not accept this write now (e.g. a drive parameter during a run)
  read_only = 8,  ///< fixed by the target (e.g. the loop rates that define its tick rate)
};
inline constexpr std::uint8_t kParamStatusCount = 9;

/// "ok", "unknown table", ..., "?" for a value outside the enum.
const char* describe(ParamStatus status) noexcept;
ParamStatus to_param_status(control::ParamCheck check) noexcept;

/// "controller_gains", "drive", "reference", "ident", "excite" ("?" otherwise).
const char* param_table_name(ParamTable table) noexcept;
/// Rows of the table, 0 for an unknown table.
std::size_t param_table_size(ParamTable table) noexcept;
/// The row's spec, nullptr for an unknown table or row.
const control::ParamSpec* param_spec(ParamId id) noexcept;
/// The id of the row whose key is `key` (first table first); false if none. A key may name its table
/// as the scenario files' group does ("ident.test", "gains.hosm_W", "drive.est_R_r_Ohm",
/// "reference.ref_kind"): then only that table is searched (the ident table's keys need it where
/// another table has the same key).
bool find_param(const char* key, ParamId& id) noexcept;

/// Everything a target holds that the host can read or write by id.
struct ParamSet {
  control::ControllerGains gains{};
  control::DriveParams drive{};
  control::ReferenceParams reference{};
  control::IdentParams ident{};    ///< ident.test none: a normal run; else the drive runs that test
  control::ExciteParams excite{};  ///< the frequency-response excitation (off unless written)
};

/// Reads the value at `id` into `value`; unknown_table / unknown_row leave `value` unchanged.
ParamStatus read_param(const ParamSet& set, ParamId id, double& value) noexcept;
/// Validates `value` against the row and stores it; any status but ok leaves `set` unchanged.
ParamStatus write_param(ParamSet& set, ParamId id, double value) noexcept;

}  // namespace smc::protocol
