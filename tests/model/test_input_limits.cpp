// Hostile and absurd inputs to the model's readers (issue 10, defects 2 and 8): every one is refused
// with a message naming the key or line and what is allowed, and none throws. Each case is a
// reproducer that aborted, wrapped or ran before the fix.
#include <QTemporaryDir>
#include <QTest>
#include <string>
#include <variant>

#include "model/json_check.h"
#include "model/load.h"
#include "model/reference_table.h"
#include "model/scenario_io.h"

using namespace smc;
using namespace smc::model;

namespace {

constexpr const char* kHead = R"({"format":"smc-workbench-scenario","version":2)";

// The error of reading `text` as a scenario ("" if it was accepted); a throw fails the test.
std::string refusal(const std::string& text) {
  try {
    const auto r = scenario_from_json(text);
    const auto* e = std::get_if<std::string>(&r);
    return e ? *e : std::string();
  } catch (const std::exception& e) {
    return std::string("THREW: ") + e.what();
  }
}

bool has(const std::string& text, const char* part) {
  return text.find(part) != std::string::npos;
}

std::string table_error(const std::string& csv) {
  const auto r = parse_reference_table_csv(csv);
  const auto* e = std::get_if<std::string>(&r);
  return e ? *e : std::string();
}

}  // namespace

class TestInputLimits : public QObject {
  Q_OBJECT
 private slots:
  void numberBeyondADoubleNamesTheKey() {
    // nlohmann throws out_of_range (not parse_error) for 1e309: it escaped and aborted every binary.
    const auto e = refusal(std::string(kHead) + R"(,"gains":{"hosm_W":1e309}})");
    QVERIFY2(has(e, "gains.hosm_W") && has(e, "1e309") && has(e, "range of a double"), e.c_str());
    const auto in_array = refusal(std::string(kHead) + R"(,"load_profile":[[0,1],[1,-1e999]]})");
    QVERIFY2(has(in_array, "load_profile[1][1]") && has(in_array, "-1e999"), in_array.c_str());
  }

  void versionOneLoadOfTheWrongTypeIsRefused() {
    // Migration wrote doc["load"]["condition"] into a number or an array: a type_error, SIGABRT.
    for (const char* load : {"5", "[1]", "\"x\"", "null"}) {
      const auto e = refusal(std::string(R"({"format":"smc-workbench-scenario","version":1,)") +
                             R"("condition":"nominal","load":)" + load + "}");
      QVERIFY2(has(e, "load must be an object"), (std::string(load) + ": " + e).c_str());
    }
    // Without "condition" the group is read as any other (and refused as such).
    const auto e = refusal(R"({"format":"smc-workbench-scenario","version":1,"load":5})");
    QVERIFY2(has(e, "load must be an object"), e.c_str());
  }

  void versionDoesNotWrap() {
    // 4294967298 = 2^32 + 2 read as an int was version 2.
    const auto e = refusal(R"({"format":"smc-workbench-scenario","version":4294967298})");
    QVERIFY2(has(e, "version 4294967298 is newer") && has(e, "1 to 2"), e.c_str());
    const auto huge = refusal(R"({"format":"smc-workbench-scenario","version":18446744073709551615})");
    QVERIFY2(has(huge, "is newer"), huge.c_str());
    const auto negative = refusal(R"({"format":"smc-workbench-scenario","version":-4294967294})");
    QVERIFY2(has(negative, "is not valid (1 to 2)"), negative.c_str());
    QVERIFY(has(refusal(R"({"format":"smc-workbench-scenario","version":2.0})"), "must be an integer"));
    QVERIFY(has(refusal(R"({"format":"smc-workbench-scenario"})"), "must be an integer"));
  }

  void duplicateKeysAreRefused() {
    const auto top = refusal(std::string(kHead) + R"(,"controller":"hosm","controller":"sgn"})");
    QVERIFY2(has(top, "duplicate key controller"), top.c_str());
    const auto inner = refusal(std::string(kHead) + R"(,"gains":{"hosm_W":8,"hosm_W":9}})");
    QVERIFY2(has(inner, "duplicate key gains.hosm_W"), inner.c_str());
    // The same key in two objects is not a duplicate.
    QCOMPARE(refusal(std::string(kHead) + R"(,"gains":{"hosm_W":8},"plant":{"J_kg_m2":0.06}})"),
             std::string());
  }

  void deepNestingIsRefused() {
    // A copy or destruction of a DOM recurses per level: 100 000 levels overflowed the stack.
    const std::string deep = std::string(kHead) + R"(,"gains":{"hosm_W":)" + std::string(100000, '[') +
                             std::string(100000, ']') + "}}";
    const auto e = refusal(deep);
    QVERIFY2(has(e, "gains.hosm_W") && has(e, "nesting deeper than 64"), e.substr(0, 200).c_str());
  }

  void wrongTypesNameTheKey() {
    const auto e = refusal(std::string(kHead) + R"(,"gains":{"hosm_W":"0x10"}})");
    QVERIFY2(has(e, "gains.hosm_W must be a number (decimal") && has(e, "'0x10'"), e.c_str());
    QVERIFY(has(refusal(std::string(kHead) + R"(,"gains":[1]})"), "gains must be an object"));
    QVERIFY(has(refusal(std::string(kHead) + R"(,"name":5})"), "name must be a string"));
    QVERIFY(has(refusal(std::string(kHead) + R"(,"reference_table":{"a":1}})"), "reference_table must be"));
    QVERIFY(has(refusal("[1,2]"), "must be a JSON object"));
    QVERIFY(has(refusal(""), "not valid JSON"));
    QVERIFY(has(refusal("{\"a\":\"\xff\"}"), "not valid JSON"));  // not UTF-8
  }

  void directoryIsNamedAsSuch() {
    QTemporaryDir dir;
    const auto r = load_scenario_file(dir.path().toStdString());
    const auto* e = std::get_if<std::string>(&r);
    QVERIFY(e);
    QVERIFY2(has(*e, "is a directory") && !has(*e, "end of input"), e->c_str());
    const auto p = read_load_profile_file(dir.path().toStdString());
    QVERIFY2(std::holds_alternative<std::string>(p) && has(std::get<std::string>(p), "is a directory"),
             "load profile");
  }

  void overridesAcceptDecimalNumbersOnly() {
    Scenario s = paper_scenario();
    const auto hex = apply_scenario_override(s, "hosm_W=0x10");  // strtod read 16
    QVERIFY(hex);
    QVERIFY2(has(*hex, "gains.hosm_W must be a number (decimal") && has(*hex, "'0x10'"), hex->c_str());
    QCOMPARE(s.gains.hosm_W, paper_scenario().gains.hosm_W);
    for (const char* bad : {"hosm_W=nan", "hosm_W=infinity", "hosm_W= 9", "hosm_W=1e", "hosm_W=.",
                            "hosm_W=1,5", "hosm_W=0b1", "hosm_W=9f"})
      QVERIFY2(apply_scenario_override(s, bad), bad);
    const auto big = apply_scenario_override(s, "hosm_W=1e309");
    QVERIFY(big);
    QVERIFY2(has(*big, "hosm_W") && has(*big, "outside the range of a double"), big->c_str());
    QVERIFY(!apply_scenario_override(s, "gains.hosm_W=+1.5e1"));
    QCOMPARE(s.gains.hosm_W, 15.0);
    QVERIFY(!apply_scenario_override(s, "plant.R_c_Ohm=inf"));  // the documented infinity
    QVERIFY(!apply_scenario_override(s, "load.condition=dcload"));
  }

  void tooFewSamplesAreRefused() {
    Scenario s = paper_scenario();
    QVERIFY(!apply_scenario_override(s, "sim.duration_s=0.02"));  // exactly 100 samples at 5 kHz
    s = paper_scenario();
    const auto tiny = apply_scenario_override(s, "sim.duration_s=1e-9");  // "completed" with 0 samples
    QVERIFY(tiny);
    QVERIFY2(has(*tiny, "too few output samples: 5e-06, a run needs at least 100") &&
                 has(*tiny, "sim.duration_s at least 0.02 s") && !has(*tiny, "sim.output_divider must"),
             tiny->c_str());
    s = paper_scenario();
    const auto sparse = apply_scenario_override(s, "sim.output_divider=1000000");  // metrics on one sample
    QVERIFY(sparse);
    QVERIFY2(has(*sparse, "sim.output_divider") && has(*sparse, "too few output samples: 0.01,") &&
                 has(*sparse, "sim.output_divider must be at most 100"),
             sparse->c_str());
  }

  void referenceTableValuesAreBounded() {
    // theta = 1e308 gave NaN in every row downstream.
    const auto big = table_error("0,0\n0.1,1e308\n0.2,-1e308\n");
    QVERIFY2(has(big, "line 2") && has(big, "theta [rad] 1e+308 is outside the allowed [-10000, 10000]"),
             big.c_str());
    // A step of 1e-300 s gave omega_ref = 1e300.
    const auto step = table_error("0,0\n1e-300,1\n1,1\n");
    QVERIFY2(has(step, "line 2") && has(step, "shorter than the minimum 1e-06 s"), step.c_str());
    // Derived slopes are bounded too: 100 rad in 1 ms is an end slope of 1e5 rad/s.
    const auto fast = table_error("0,0\n0.001,100\n1,100\n");
    QVERIFY2(has(fast, "omega derived") && has(fast, "space the rows"), fast.c_str());
    const auto sharp = table_error("0,0\n0.5,0\n0.50001,0.1\n1,0.1\n");
    QVERIFY2(has(sharp, "alpha derived") && has(sharp, "[-1e+08, 1e+08]"), sharp.c_str());
    QVERIFY(has(table_error("0,0,1e5\n1,0,0\n"), "omega [rad/s] 100000 is outside"));
    QVERIFY(has(table_error("0,0\n2e4,1\n"), "t [s] 20000 is outside"));
    // A step of 1 rad over 1 ms (derived alpha 6e6 rad/s^2) is still a table.
    QCOMPARE(table_error("0,0\n0.5,0\n0.501,1\n2,1\n"), std::string());
  }

  void loadProfileValuesAreBounded() {
    const auto r = parse_load_profile_csv("0,0\n1,1e308\n");
    QVERIFY(std::holds_alternative<std::string>(r));
    const auto& e = std::get<std::string>(r);
    QVERIFY2(has(e, "line 2") && has(e, "torque 1e+308 N m is outside the allowed [-100, 100] N m"),
             e.c_str());
    QVERIFY(std::holds_alternative<std::string>(parse_load_profile_csv("0,0\n1e5,1\n")));
    // Through a scenario, the key names the table.
    const auto s = refusal(std::string(kHead) + R"(,"load_profile":[[0,0],[1,500]]})");
    QVERIFY2(has(s, "load_profile: load profile, line 2") && has(s, "torque"), s.c_str());
  }

  void derivedTableColumnsAreNotWritten() {
    // Found by fuzz_scenario: a table given theta and omega was written with the derived alpha, which
    // failed the consistency check of a given alpha, so the saved scenario (or session) did not read.
    const std::string doc =
        std::string(kHead) +
        R"(,"reference":{"ref_kind":"table"},"reference_table":[[0,0,0],[0.5,1,7],[1,1.5,0]]})";
    const auto r = scenario_from_json(doc);
    QVERIFY(std::holds_alternative<Scenario>(r));
    const std::string text = scenario_to_json(std::get<Scenario>(r));
    QVERIFY2(has(text, "[\n      0.5,\n      1.0,\n      7.0\n    ]"), text.c_str());  // three columns
    const auto again = scenario_from_json(text);
    QVERIFY2(std::holds_alternative<Scenario>(again), refusal(text).c_str());
    const auto& a = *std::get<Scenario>(r).reference_table;
    const auto& b = *std::get<Scenario>(again).reference_table;
    QVERIFY(a.alpha == b.alpha && b.alpha_derived && !b.omega_derived);
    QCOMPARE(scenario_to_json(std::get<Scenario>(again)), text);
    // Two given columns stay two.
    const auto two = scenario_from_json(
        std::string(kHead) + R"(,"reference":{"ref_kind":"table"},"reference_table":[[0,0],[1,2]]})");
    QVERIFY(std::holds_alternative<Scenario>(two));
    QVERIFY(has(scenario_to_json(std::get<Scenario>(two)), "[\n      1.0,\n      2.0\n    ]"));
  }

  void checkerPathsAndAcceptance() {
    QVERIFY(!check_json_text(R"({"a":[1,{"b":2,"c":[true,null,"x"]}],"d":{}})"));
    const auto e = check_json_text(R"({"runs":[{"x":1},{"scenario":{"k":1,"k":2}}]})");
    QVERIFY(e);
    QVERIFY2(has(*e, "duplicate key runs[1].scenario.k"), e->c_str());
    const auto top = check_json_text("1e400");
    QVERIFY(top && has(*top, "the document: the number 1e400"));
    QVERIFY(check_json_text(std::string(64, '[') + std::string(64, ']')) == std::nullopt);
    QVERIFY(check_json_text(std::string(65, '[') + std::string(65, ']')));
  }
};

QTEST_APPLESS_MAIN(TestInputLimits)
#include "test_input_limits.moc"
