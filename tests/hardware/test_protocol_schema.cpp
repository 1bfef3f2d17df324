// The schema hash (FNV-1a vectors, a hand-built schema with its documented hash, stable for the
// built-in tables, changed by any change of a hashed field of any row, unchanged by symbols and help
// texts) and the parameter ids: resolution by table and row, range-checked writes, read-back.
#include <QTest>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "control/controller_params.h"
#include "control/drive_params.h"
#include "control/excitation.h"
#include "control/ident_sequence.h"
#include "control/reference.h"
#include "hardware/protocol/params.h"
#include "hardware/protocol/schema.h"

using namespace smc::protocol;
using smc::control::ParamSpec;

namespace {

// A copy of the tables (ParamSpec rows only), to be modified and hashed.
struct Tables {
  std::vector<ParamSpec> t[kParamTableCount];
  std::vector<std::string> controllers, references;
};

template <typename Span>
std::vector<ParamSpec> specs(Span rows) {
  std::vector<ParamSpec> out;
  for (const auto& r : rows) out.push_back(r.spec);
  return out;
}

Tables builtin() {
  Tables t;
  t.t[0] = specs(smc::control::controller_gain_table());
  t.t[1] = specs(smc::control::drive_param_table());
  t.t[2] = specs(smc::control::reference_param_table());
  t.t[3] = specs(smc::control::ident_param_table());
  t.t[4] = specs(smc::control::excite_param_table());
  for (const auto k : smc::control::kAllControllerKinds)
    t.controllers.emplace_back(smc::control::controller_name(k));
  for (std::size_t k = 0; k < smc::control::kReferenceKindCount; ++k)
    t.references.emplace_back(smc::control::reference_kind_name(static_cast<smc::control::ReferenceKind>(k)));
  return t;
}

// The definition of docs/protocol.md, "Schema hash", applied to a copy.
std::uint32_t hash_of(const Tables& t) {
  SchemaHasher h;
  for (std::uint8_t i = 0; i < kParamTableCount; ++i) {
    h.table(i, t.t[i].size());
    for (const ParamSpec& s : t.t[i]) h.row(s);
  }
  h.names(kSchemaControllerKinds, t.controllers.size());
  for (const auto& n : t.controllers) h.name(n);
  h.names(kSchemaReferenceKinds, t.references.size());
  for (const auto& n : t.references) h.name(n);
  return h.value();
}

// The smallest change of a value: its last mantissa bit (the hash reads the bit pattern).
double flip_lowest_bit(double x) {
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(x) ^ 1u);
}

}  // namespace

class TestProtocolSchema : public QObject {
  Q_OBJECT
 private slots:
  void fnv1aVectors() {
    // The FNV reference test vectors (draft-eastlake-fnv, FNV-1a 32-bit).
    QCOMPARE(fnv1a32(std::string_view("")), 0x811C9DC5u);
    QCOMPARE(fnv1a32(std::string_view("a")), 0xE40C292Cu);
    QCOMPARE(fnv1a32(std::string_view("foobar")), 0xBF9CF968u);
    QCOMPARE(fnv1a32(std::string_view("123456789")), 0xBB86B11Cu);
    static_assert(fnv1a32(std::string_view("a")) == 0xE40C292Cu);  // usable at compile time
  }

  void handBuiltSchemaHasItsDocumentedHash() {
    // docs/protocol.md: one table 0 with one row {key "k", unit "A", min 0, max 1, default 0.5,
    // max_inclusive only}, then the controller kinds "hosm", "sgn".
    SchemaHasher h;
    h.table(0, 1);
    h.row(ParamSpec{"k", "sym", "A", 0.5, 0.0, 1.0, false, true, false, "help"});
    h.names(kSchemaControllerKinds, 2);
    h.name("hosm");
    h.name("sgn");
    QCOMPARE(h.value(), 0xA414682Bu);
  }

  void builtinHashIsTheDefinitionAndStable() {
    const std::uint32_t a = schema_hash();
    QCOMPARE(schema_hash(), a);
    QCOMPARE(hash_of(builtin()), a);
    QVERIFY(a != kFnv1aOffset);
    qInfo("schema hash of this build: 0x%08X", a);
  }

  void anyHashedFieldOfAnyRowChangesTheHash() {
    const Tables base = builtin();
    const std::uint32_t h0 = hash_of(base);
    const std::string new_key = "x_renamed", new_unit = "furlong";
    int checked = 0;
    for (std::size_t ti = 0; ti < kParamTableCount; ++ti) {
      for (std::size_t r = 0; r < base.t[ti].size(); ++r) {
        for (int field = 0; field < 8; ++field) {
          Tables m = base;
          ParamSpec& s = m.t[ti][r];
          switch (field) {
            case 0:
              s.key = new_key.c_str();
              break;
            case 1:
              s.unit = new_unit.c_str();
              break;
            case 2:
              s.min_value = flip_lowest_bit(s.min_value);
              break;
            case 3:
              s.max_value = flip_lowest_bit(s.max_value);
              break;
            case 4:
              s.default_value = flip_lowest_bit(s.default_value);
              break;
            case 5:
              s.min_inclusive = !s.min_inclusive;
              break;
            case 6:
              s.max_inclusive = !s.max_inclusive;
              break;
            case 7:
              s.integer = !s.integer;
              break;
          }
          QVERIFY2(hash_of(m) != h0,
                   qPrintable(QString("table %1 row %2 field %3").arg(ti).arg(r).arg(field)));
          ++checked;
        }
      }
    }
    QVERIFY(checked > 8 * 40);
  }

  void orderAndStructureChangeTheHash() {
    const Tables base = builtin();
    const std::uint32_t h0 = hash_of(base);
    Tables m = base;
    std::swap(m.t[0][0], m.t[0][1]);  // two rows swapped: their ids swap
    QVERIFY(hash_of(m) != h0);
    m = base;
    m.t[1].insert(m.t[1].begin(), m.t[0].back());  // last gain moved to the front of the drive table
    m.t[0].pop_back();
    QVERIFY(hash_of(m) != h0);
    m = base;
    m.t[2].pop_back();  // a row removed
    QVERIFY(hash_of(m) != h0);
    m = base;
    std::swap(m.controllers[0], m.controllers[1]);  // controller kinds renumbered
    QVERIFY(hash_of(m) != h0);
    m = base;
    m.references.back() = "lookup";
    QVERIFY(hash_of(m) != h0);
  }

  void presentationTextIsNotHashed() {
    Tables m = builtin();
    const std::uint32_t h0 = hash_of(m);
    m.t[0][0].symbol = "beta (renamed)";
    m.t[1][3].help = "Reworded help text";
    QCOMPARE(hash_of(m), h0);
  }

  void paramIdsResolveByTableAndRow() {
    QCOMPARE(param_table_size(ParamTable::controller_gains), smc::control::controller_gain_table().size());
    QCOMPARE(param_table_size(ParamTable::drive), smc::control::drive_param_table().size());
    QCOMPARE(param_table_size(ParamTable::reference), smc::control::reference_param_table().size());
    QCOMPARE(param_table_size(ParamTable::ident), smc::control::ident_param_table().size());
    QCOMPARE(param_table_size(static_cast<ParamTable>(kParamTableCount)), std::size_t{0});
    ParamId id;
    QVERIFY(find_param("hosm_W", id));
    QCOMPARE(id.table, ParamTable::controller_gains);
    QCOMPARE(id.row, std::uint16_t{2});
    QCOMPARE(QString(param_spec(id)->key), QString("hosm_W"));
    QVERIFY(find_param("est_R_r_Ohm", id));
    QCOMPARE(id.table, ParamTable::drive);
    QVERIFY(find_param("cos_T_s", id));
    QCOMPARE(id.table, ParamTable::reference);
    QCOMPARE(id.row, std::uint16_t{2});
    QVERIFY(!find_param("no_such_key", id));
    // The identification test's table (protocol 4), by its own key or with the scenario's group.
    QVERIFY(find_param("dc_i2_A", id));
    QCOMPARE(id.table, ParamTable::ident);
    QVERIFY(find_param("ident.test", id));
    QCOMPARE(id.table, ParamTable::ident);
    QCOMPARE(id.row, std::uint16_t{0});
    QVERIFY(find_param("gains.hosm_W", id));
    QCOMPARE(id.table, ParamTable::controller_gains);
    QVERIFY(find_param("drive.est_R_r_Ohm", id));
    QCOMPARE(id.table, ParamTable::drive);
    QVERIFY(!find_param("ident.hosm_W", id));   // a key of another table
    QVERIFY(!find_param("plant.R_r_Ohm", id));  // not a target parameter
    QVERIFY(param_spec({ParamTable::drive, 9999}) == nullptr);
    QVERIFY(param_spec({static_cast<ParamTable>(9), 0}) == nullptr);
  }

  void writeValidatesAndReadsBack() {
    ParamSet set;
    ParamId w;
    QVERIFY(find_param("hosm_W", w));
    double v = 0.0;
    QCOMPARE(read_param(set, w, v), ParamStatus::ok);
    QCOMPARE(v, 8.0);  // the paper's default
    QCOMPARE(write_param(set, w, 9.5), ParamStatus::ok);
    QCOMPARE(set.gains.hosm_W, 9.5);
    QCOMPARE(read_param(set, w, v), ParamStatus::ok);
    QCOMPARE(v, 9.5);
    // Refusals change nothing.
    QCOMPARE(write_param(set, w, 2e4), ParamStatus::above_max);
    QCOMPARE(write_param(set, w, 0.0), ParamStatus::below_min);  // (0, 1e4]
    QCOMPARE(write_param(set, w, std::nan("")), ParamStatus::not_a_number);
    QCOMPARE(set.gains.hosm_W, 9.5);
    ParamId form;
    QVERIFY(find_param("hosm_form", form));
    QCOMPARE(write_param(set, form, 0.5), ParamStatus::not_integer);
    QCOMPARE(write_param(set, form, 1.0), ParamStatus::ok);
    QCOMPARE(set.gains.hosm_form, 1.0);
    ParamId s0;
    QVERIFY(find_param("hosm_s0_rad_per_s", s0));
    QCOMPARE(write_param(set, s0, std::numeric_limits<double>::infinity()), ParamStatus::ok);
    ParamId div;
    QVERIFY(find_param("position_divider", div));
    QCOMPARE(write_param(set, div, 4.0), ParamStatus::ok);
    QCOMPARE(set.drive.position_divider, 4.0);
    ParamId test;  // the identification test (table ident): an enumeration 0..4
    QVERIFY(find_param("ident.test", test));
    QCOMPARE(write_param(set, test, 5.0), ParamStatus::above_max);
    QCOMPARE(write_param(set, test, 1.0), ParamStatus::ok);
    QCOMPARE(smc::control::ident_test(set.ident), smc::control::IdentTest::dc);
    ParamId kind;
    QVERIFY(find_param("ref_kind", kind));
    QCOMPARE(write_param(set, kind, 6.0), ParamStatus::above_max);
    QCOMPARE(write_param(set, kind, 2.0), ParamStatus::ok);
    QCOMPARE(set.reference.ref_kind, 2.0);
    QCOMPARE(write_param(set, {ParamTable::drive, 500}, 1.0), ParamStatus::unknown_row);
    QCOMPARE(write_param(set, {static_cast<ParamTable>(7), 0}, 1.0), ParamStatus::unknown_table);
    v = 123.0;
    QCOMPARE(read_param(set, {static_cast<ParamTable>(7), 0}, v), ParamStatus::unknown_table);
    QCOMPARE(v, 123.0);
    QCOMPARE(QString(describe(ParamStatus::above_max)), QString("is above the maximum"));
  }
};

QTEST_APPLESS_MAIN(TestProtocolSchema)
#include "test_protocol_schema.moc"
