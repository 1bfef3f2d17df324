#include "hardware/protocol/schema.h"

#include <bit>

#include "control/controller_params.h"
#include "control/drive_params.h"
#include "control/ident_sequence.h"
#include "control/reference.h"
#include "hardware/protocol/params.h"

namespace smc::protocol {

void SchemaHasher::u16(std::size_t v) noexcept {
  byte(static_cast<std::uint8_t>(v & 0xFFu));
  byte(static_cast<std::uint8_t>((v >> 8) & 0xFFu));
}

void SchemaHasher::f64(double v) noexcept {
  const auto bits = std::bit_cast<std::uint64_t>(v);
  for (int i = 0; i < 8; ++i) byte(static_cast<std::uint8_t>(bits >> (8 * i)));
}

void SchemaHasher::text(const char* s) noexcept {
  for (; s != nullptr && *s != '\0'; ++s) byte(static_cast<std::uint8_t>(*s));
  byte(0);  // the terminator separates fields: ("ab", "c") and ("a", "bc") hash differently
}

void SchemaHasher::table(std::uint8_t section, std::size_t rows) noexcept {
  byte(section);
  u16(rows);
}

void SchemaHasher::row(const control::ParamSpec& spec) noexcept {
  text(spec.key);
  text(spec.unit);
  f64(spec.min_value);
  f64(spec.max_value);
  f64(spec.default_value);
  byte(static_cast<std::uint8_t>((spec.min_inclusive ? 1u : 0u) | (spec.max_inclusive ? 2u : 0u) |
                                 (spec.integer ? 4u : 0u)));
}

void SchemaHasher::names(std::uint8_t section, std::size_t count) noexcept {
  byte(section);
  u16(count);
}

void SchemaHasher::name(std::string_view n) noexcept {
  for (const char c : n) byte(static_cast<std::uint8_t>(c));
  byte(0);
}

namespace {

template <typename S>
void add_table(SchemaHasher& h, ParamTable id, std::span<const control::FieldSpec<S, control::real_t>> rows) {
  h.table(static_cast<std::uint8_t>(id), rows.size());
  for (const auto& r : rows) h.row(r.spec);
}

}  // namespace

std::uint32_t schema_hash() noexcept {
  SchemaHasher h;
  add_table(h, ParamTable::controller_gains, control::controller_gain_table());
  add_table(h, ParamTable::drive, control::drive_param_table());
  add_table(h, ParamTable::reference, control::reference_param_table());
  add_table(h, ParamTable::ident, control::ident_param_table());
  add_table(h, ParamTable::excite, control::excite_param_table());
  h.names(kSchemaControllerKinds, control::kControllerCount);
  for (const auto kind : control::kAllControllerKinds) h.name(control::controller_name(kind));
  h.names(kSchemaReferenceKinds, control::kReferenceKindCount);
  for (std::size_t k = 0; k < control::kReferenceKindCount; ++k)
    h.name(control::reference_kind_name(static_cast<control::ReferenceKind>(k)));
  return h.value();
}

}  // namespace smc::protocol
