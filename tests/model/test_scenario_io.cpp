// Scenario documents (model/scenario_io.h): the round trip keeps every parameter of every table, the
// presets in resources/scenarios load and validate, version 1 migrates, every refusal names its key,
// and --set style overrides behave as documented.
#include <QDir>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QTest>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <variant>

#include "model/scenario_io.h"

using namespace smc;
using namespace smc::model;

namespace {

// Calls f(group, table, params) for every parameter group of a scenario, in file order.
template <typename Sc, typename F>
void for_each_group(Sc& s, F&& f) {
  f("plant", plant_param_table(), s.plant);
  f("inverter", inverter_param_table(), s.inverter);
  f("sensors", sensor_param_table(), s.sensors);
  f("load", load_param_table(), s.load);
  f("drive", control::drive_param_table(), s.drive);
  f("gains", control::controller_gain_table(), s.gains);
  f("reference", control::reference_param_table(), s.reference);
  f("sim", sim_param_table(), s.sim);
}

// Every parameter as "group.key" -> value.
std::map<std::string, double> values_of(const Scenario& s) {
  std::map<std::string, double> v;
  for_each_group(s, [&](const char* group, auto table, const auto& params) {
    for (const auto& row : table)
      v[std::string(group) + "." + row.spec.key] = static_cast<double>(params.*row.field);
  });
  return v;
}

// Parameters whose values differ (exactly; inf equals inf), "group.key: a != b" each.
QStringList value_differences(const Scenario& a, const Scenario& b) {
  QStringList out;
  const auto va = values_of(a), vb = values_of(b);
  for (const auto& [key, x] : va) {
    const double y = vb.at(key);
    if (!(x == y))
      out << QString("%1: %2 != %3").arg(QString::fromStdString(key)).arg(x, 0, 'g', 17).arg(y, 0, 'g', 17);
  }
  return out;
}

// A value inside the row's range that differs from its default, with all 17 digits in use so a
// lossy writer shows. Integers step by one; an infinite default becomes finite.
double perturbed(const control::ParamSpec& p) {
  if (p.integer) return p.default_value < p.max_value ? p.default_value + 1.0 : p.default_value - 1.0;
  if (std::isinf(p.default_value)) return 12.345678901234567;
  for (const double f : {1.0123456789012345, 0.9876543210987654}) {
    const double v = p.default_value * f;
    if (v != p.default_value && control::check_param(p, v) == control::ParamCheck::ok) return v;
  }
  const double hi = std::isinf(p.max_value) ? p.min_value + 1.0 : std::min(p.max_value, p.min_value + 1.0);
  return p.min_value + (hi - p.min_value) * 0.3183098861837907;
}

Scenario loaded(const std::variant<Scenario, std::string>& r) {
  if (const auto* e = std::get_if<std::string>(&r))
    qFatal("expected a scenario, got the error: %s", e->c_str());
  return std::get<Scenario>(r);
}

QString error_of(const std::variant<Scenario, std::string>& r) {
  const auto* e = std::get_if<std::string>(&r);
  return e ? QString::fromStdString(*e) : QString();
}

QString preset_path(const char* file) {
  return QStringLiteral(SMC_SCENARIOS_DIR "/") + file;
}

QJsonObject preset_json(const char* file) {
  QFile f(preset_path(file));
  if (!f.open(QIODevice::ReadOnly)) qFatal("cannot open %s", file);
  return QJsonDocument::fromJson(f.readAll()).object();
}

std::string to_text(const QJsonObject& o) {
  return QJsonDocument(o).toJson().toStdString();
}

const char* const kPresets[] = {"paper-dcload-full.json", "paper-dcload.json", "paper-inertia.json",
                                "paper-nominal.json", "paper.json"};

}  // namespace

class TestScenarioIo : public QObject {
  Q_OBJECT
 private slots:
  void roundTripKeepsEveryParameter() {
    Scenario s;
    s.name = "round trip";
    s.description = "every value changed, \"quoted\" and\nmultiline";
    s.controller = control::ControllerKind::slotine;
    int rows = 0;
    for_each_group(s, [&](const char* group, auto table, auto& params) {
      for (const auto& row : table) {
        const double v = perturbed(row.spec);
        QVERIFY2(control::check_param(row.spec, v) == control::ParamCheck::ok, row.spec.key);
        QVERIFY2(v != row.spec.default_value, (std::string(group) + "." + row.spec.key).c_str());
        params.*row.field = v;
        ++rows;
      }
    });
    QVERIFY(rows > 80);  // every table took part
    // Cross-field rules and the special values the brief names.
    s.plant.R_c_Ohm = kInf;
    s.inverter.f_pwm_Hz = static_cast<double>(s.drive.f_current_Hz);  // PWM mode: one period per tick
    s.load.condition = static_cast<double>(LoadCondition::user_profile);
    s.load_profile =
        std::get<LoadProfile>(parse_load_profile_csv("0,0.5\n0.3333333333333333,1.7\n1.1,-2.25\n"));
    s.reference.ref_kind = static_cast<double>(control::ReferenceKind::table);
    std::string csv;
    for (int k = 0; k <= 10; ++k) {
      const double t = 0.1 * k + 1e-3 / 3.0;
      char line[128];
      std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g\n", t, std::sin(t), std::cos(t),
                    -std::sin(t));
      csv += line;
    }
    auto table = parse_reference_table_csv(csv);
    if (auto* e = std::get_if<std::string>(&table)) QFAIL(e->c_str());
    s.reference_table = std::get<OwnedReferenceTable>(std::move(table));
    const auto problems = validate_scenario(s);
    QVERIFY2(problems.empty(), problems.empty() ? "" : problems.front().c_str());

    const std::string text = scenario_to_json(s);
    const auto doc = QJsonDocument::fromJson(QByteArray::fromStdString(text)).object();
    QCOMPARE(doc["format"].toString(), QStringLiteral("smc-workbench-scenario"));
    QCOMPARE(doc["version"].toInt(), 2);
    QCOMPARE(doc["plant"].toObject()["R_c_Ohm"].toString(), QStringLiteral("inf"));  // documented form

    const Scenario back = loaded(scenario_from_json(text));
    const auto diff = value_differences(s, back);
    QVERIFY2(diff.isEmpty(), qPrintable(diff.join("; ")));
    QVERIFY(std::isinf(back.plant.R_c_Ohm));
    QCOMPARE(back.name, s.name);
    QCOMPARE(back.description, s.description);
    QVERIFY(back.controller == control::ControllerKind::slotine);
    QVERIFY(back.load_profile.has_value());
    QCOMPARE(back.load_profile->points.size(), s.load_profile->points.size());
    for (std::size_t k = 0; k < s.load_profile->points.size(); ++k) {
      QVERIFY(back.load_profile->points[k].t_s == s.load_profile->points[k].t_s);
      QVERIFY(back.load_profile->points[k].T_N_m == s.load_profile->points[k].T_N_m);
    }
    QVERIFY(back.reference_table.has_value());
    const auto &a = *s.reference_table, &b = *back.reference_table;
    QCOMPARE(b.t.size(), a.t.size());
    for (std::size_t k = 0; k < a.t.size(); ++k) {
      QVERIFY(b.t[k] == a.t[k]);
      QVERIFY(b.theta[k] == a.theta[k]);
      QVERIFY(b.omega[k] == a.omega[k]);
      QVERIFY(b.alpha[k] == a.alpha[k]);
    }
    QCOMPARE(scenario_to_json(back), text);  // and the writer is stable
  }

  void roundTripOfTheDefaultsHasNoTables() {
    const Scenario s = paper_scenario(control::ControllerKind::ppi, LoadCondition::dc_load);
    const Scenario back = loaded(scenario_from_json(scenario_to_json(s)));
    QVERIFY(value_differences(s, back).isEmpty());
    QVERIFY(!back.load_profile && !back.reference_table);
    QVERIFY(back.controller == control::ControllerKind::ppi);
  }

  void presetsAreExactlyTheListedFiles() {
    const QDir dir(QStringLiteral(SMC_SCENARIOS_DIR));
    QStringList expected;
    for (const char* f : kPresets) expected << f;
    QCOMPARE(dir.entryList({"*.json"}, QDir::Files, QDir::Name), expected);
    QFile readme(dir.filePath("README.md"));
    QVERIFY(readme.open(QIODevice::ReadOnly));
    const QString text = QString::fromUtf8(readme.readAll());
    for (const char* f : kPresets) QVERIFY2(text.contains(QString("`%1`").arg(f)), f);
  }

  void everyPresetLoadsAndValidates() {
    for (const char* f : kPresets) {
      const auto r = load_scenario_file(preset_path(f).toStdString());
      QVERIFY2(std::holds_alternative<Scenario>(r), qPrintable(error_of(r)));
      const auto& s = std::get<Scenario>(r);
      QVERIFY2(validate_scenario(s).empty(), f);
      QVERIFY2(s.description.size() > 40, f);
      const auto doc = preset_json(f);
      QCOMPARE(doc["format"].toString(), QStringLiteral("smc-workbench-scenario"));
      QCOMPARE(doc["version"].toInt(), 2);
    }
  }

  void presetsHoldThePaperConditions() {
    const double J_rotor = PlantParams{}.J_kg_m2;
    const Scenario paper = loaded(load_scenario_file(preset_path("paper.json").toStdString()));
    QVERIFY(paper.controller == control::ControllerKind::hosm);
    QVERIFY(value_differences(paper, paper_scenario()).isEmpty());
    QCOMPARE(paper.load.T0_N_m, 0.0);
    QCOMPARE(paper.load.J_added_kg_m2, 0.0);
    const Scenario nominal = loaded(load_scenario_file(preset_path("paper-nominal.json").toStdString()));
    QVERIFY(value_differences(nominal, paper).isEmpty());
    QVERIFY(nominal.controller == control::ControllerKind::hosm);

    const Scenario inertia = loaded(load_scenario_file(preset_path("paper-inertia.json").toStdString()));
    QCOMPARE(inertia.load.condition, 1.0);
    QVERIFY(std::abs(inertia.plant.J_kg_m2 + inertia.load.J_added_kg_m2 - 2.0 * J_rotor) <
            1e-15);  // J doubles
    QVERIFY(
        value_differences(inertia, paper_scenario(control::ControllerKind::hosm, LoadCondition::high_inertia))
            .isEmpty());

    const Scenario dc = loaded(load_scenario_file(preset_path("paper-dcload.json").toStdString()));
    QCOMPARE(dc.load.condition, 2.0);
    QVERIFY(std::abs(dc.load.T0_N_m - 0.25 * 14.96) < 1e-12);  // 25 % of rated
    QCOMPARE(dc.load.ripple_ratio, 0.1);
    QCOMPARE(dc.load.ripple_Hz, 100.0);
    QVERIFY(dc.load.ramp_start_s < 0.0);  // ramped in before t = 0

    const Scenario full = loaded(load_scenario_file(preset_path("paper-dcload-full.json").toStdString()));
    QCOMPARE(full.load.condition, 2.0);
    QCOMPARE(full.load.T0_N_m, 14.96);
    const auto diff = value_differences(full, dc);
    QCOMPARE(diff.size(), 1);  // only T0
    QVERIFY(diff.front().startsWith("load.T0_N_m"));
    const QString d = QString::fromStdString(full.description);
    QVERIFY2(d.contains("9 A") && d.contains("tracking lost"), qPrintable(d));
  }

  void presetsListOnlyWhatDiffers() {
    // Removing any listed entry must change the scenario, else the entry repeats a default.
    for (const char* f : kPresets) {
      const QJsonObject doc = preset_json(f);
      const std::string full = scenario_to_json(loaded(scenario_from_json(to_text(doc))));
      for (const QString& key : doc.keys()) {
        if (key == "format" || key == "version" || key == "description") continue;
        if (doc[key].isObject()) {
          const QJsonObject group = doc[key].toObject();
          for (const QString& k : group.keys()) {
            QJsonObject g = group, d = doc;
            g.remove(k);
            d[key] = g;
            const std::string without = scenario_to_json(loaded(scenario_from_json(to_text(d))));
            QVERIFY2(without != full, qPrintable(QString("%1: %2.%3 repeats a default").arg(f, key, k)));
          }
        } else {
          QJsonObject d = doc;
          d.remove(key);
          const std::string without = scenario_to_json(loaded(scenario_from_json(to_text(d))));
          QVERIFY2(without != full, qPrintable(QString("%1: %2 repeats a default").arg(f, key)));
        }
      }
    }
  }

  void versionOneMigrates() {
    const char* v1 =
        R"({"format": "smc-workbench-scenario", "version": 1, "name": "old", "condition": "dcload",
      "controller": "slotine",
      "plant": {"Rs": 0.6, "Rc": "inf", "J": 0.07},
      "load": {"T0": 5.0, "f_r": 50},
      "gains": {"k_slot": 8.5, "phi": 0.7},
      "drive": {"i*dse": 8.0},
      "sensors": {"lines": 1024},
      "reference": {"ref": "smooth", "A": 2.0},
      "sim": {"T_run": 1.5}})";
    const char* v2 =
        R"({"format": "smc-workbench-scenario", "version": 2, "name": "old", "controller": "slotine",
      "plant": {"R_s_Ohm": 0.6, "R_c_Ohm": "inf", "J_kg_m2": 0.07},
      "load": {"condition": "dcload", "T0_N_m": 5.0, "ripple_Hz": 50},
      "gains": {"slot_k_A": 8.5, "slot_phi_rad_per_s": 0.7},
      "drive": {"i_dse_ref_A": 8.0},
      "sensors": {"encoder_lines": 1024},
      "reference": {"ref_kind": "smooth", "cos_A_rad": 2.0},
      "sim": {"duration_s": 1.5}})";
    const Scenario a = loaded(scenario_from_json(v1));
    const Scenario b = loaded(scenario_from_json(v2));
    QCOMPARE(scenario_to_json(a), scenario_to_json(b));
    // And the values are the ones written, on top of the DC-load preset.
    QCOMPARE(a.plant.R_s_Ohm, 0.6);
    QVERIFY(std::isinf(a.plant.R_c_Ohm));
    QCOMPARE(a.load.condition, 2.0);
    QCOMPARE(a.load.T0_N_m, 5.0);
    QCOMPARE(a.load.ripple_Hz, 50.0);
    QCOMPARE(a.load.ripple_ratio, 0.1);  // from the preset
    QCOMPARE(a.reference.ref_kind, 1.0);
    QCOMPARE(a.sensors.encoder_lines, 1024.0);
    QCOMPARE(a.sim.duration_s, 1.5);
    QVERIFY(a.controller == control::ControllerKind::slotine);
    // A paper symbol is not a key of version 2.
    const auto r =
        scenario_from_json(R"({"format": "smc-workbench-scenario", "version": 2, "plant": {"Rs": 0.6}})");
    QVERIFY2(error_of(r).contains("plant.Rs"), qPrintable(error_of(r)));
  }

  void refusalsNameTheirKey_data() {
    QTest::addColumn<QString>("doc");
    QTest::addColumn<QStringList>("expected");
    const QString head = R"({"format": "smc-workbench-scenario", "version": 2, )";
    QTest::addRow("unknown top-level key")
        << head + R"("bogus_group": {}})" << QStringList{"unknown key bogus_group"};
    QTest::addRow("unknown key in a group")
        << head + R"("gains": {"hosm_X": 1}})" << QStringList{"unknown key gains.hosm_X"};
    QTest::addRow("wrong type") << head + R"("plant": {"R_s_Ohm": "abc"}})"
                                << QStringList{"plant.R_s_Ohm must be a number"};
    QTest::addRow("wrong type, bool")
        << head + R"("plant": {"R_s_Ohm": true}})" << QStringList{"plant.R_s_Ohm must be a number"};
    QTest::addRow("group not an object") << head + R"("plant": 3})" << QStringList{"plant must be an object"};
    QTest::addRow("out of range") << head + R"("gains": {"hosm_W": -1}})"
                                  << QStringList{"gains.hosm_W", "-1", "(0, 10000] 1/s"};
    QTest::addRow("not a whole number")
        << head + R"("plant": {"pole_pairs": 2.5}})" << QStringList{"plant.pole_pairs", "whole number"};
    QTest::addRow("infinity where none is allowed")
        << head + R"("plant": {"J_kg_m2": "inf"}})" << QStringList{"plant.J_kg_m2", "(0, 100] kg m^2"};
    QTest::addRow("unknown condition name")
        << head + R"("load": {"condition": "heavy"}})" << QStringList{"load.condition", "heavy", "dcload"};
    QTest::addRow("unknown reference kind")
        << head + R"("reference": {"ref_kind": "zigzag"}})" << QStringList{"reference.ref_kind", "zigzag"};
    QTest::addRow("unknown controller")
        << head + R"("controller": "pid"})" << QStringList{"controller", "hosm"};
    QTest::addRow("cross-field rule")
        << head + R"("reference": {"ref_kind": "table"}})" << QStringList{"reference table"};
    QTest::addRow("newer version") << R"({"format": "smc-workbench-scenario", "version": 3})"
                                   << QStringList{"version 3", "newer"};
    QTest::addRow("version not an integer") << R"({"format": "smc-workbench-scenario", "version": "2"})"
                                            << QStringList{"\"version\" must be an integer"};
    QTest::addRow("wrong format") << R"({"format": "smc-workbench-session", "version": 2})"
                                  << QStringList{"format", "smc-workbench-scenario"};
    QTest::addRow("no format") << R"({"version": 2})" << QStringList{"format"};
    QTest::addRow("not an object") << "[1, 2, 3]" << QStringList{"JSON object"};
    QTest::addRow("not JSON at all") << "R_s_Ohm = 0.55" << QStringList{"not valid JSON", "line 1"};
    const std::string whole = scenario_to_json(paper_scenario());
    QTest::addRow("truncated JSON") << QString::fromStdString(
                                           whole.substr(0, whole.find(',', whole.size() / 2) + 1))
                                    << QStringList{"not valid JSON", "end of input"};
    QTest::addRow("truncated inside a string")
        << QString::fromStdString(whole.substr(0, whole.find("R_s_Ohm") + 3))
        << QStringList{"not valid JSON", "line "};
    QTest::addRow("empty file") << "" << QStringList{"not valid JSON"};
  }
  // Enumeration rows (control::ParamSpec::names): files hold their names; a file of before the names
  // (numbers) still reads; a name that is none is refused with the names allowed.
  void enumerationRowsUseNames_data() {
    QTest::addColumn<QString>("group");
    QTest::addColumn<QString>("key");
    QTest::addColumn<QString>("name");
    QTest::addColumn<double>("value");
    QTest::newRow("inverter mode") << "inverter"
                                   << "mode"
                                   << "pwm" << 1.0;
    QTest::newRow("modulation") << "inverter"
                                << "modulation"
                                << "sinusoidal" << 0.0;
    QTest::newRow("plant integration") << "sim"
                                       << "integration"
                                       << "rk4" << 1.0;
    QTest::newRow("HOSM form") << "gains"
                               << "hosm_form"
                               << "eq12" << 1.0;
    QTest::newRow("reference kind") << "reference"
                                    << "ref_kind"
                                    << "step" << 2.0;
  }
  void enumerationRowsUseNames() {
    QFETCH(QString, group);
    QFETCH(QString, key);
    QFETCH(QString, name);
    QFETCH(double, value);
    const auto value_of = [&](const Scenario& sc) {
      double v = std::nan("");
      for_each_group(sc, [&](const char* g, auto table, auto& params) {
        for (const auto& row : table)
          if (group == g && key == row.spec.key) v = static_cast<double>(params.*row.field);
      });
      return v;
    };
    const std::string head = "{\"format\": \"smc-workbench-scenario\", \"version\": 2, \"" +
                             group.toStdString() + "\": {\"" + key.toStdString() + "\": ";
    const auto by_name = scenario_from_json(head + "\"" + name.toStdString() + "\"}}");
    QVERIFY2(std::holds_alternative<Scenario>(by_name), qPrintable(error_of(by_name)));
    QCOMPARE(value_of(std::get<Scenario>(by_name)), value);
    const auto by_number = scenario_from_json(head + QString::number(value).toStdString() + "}}");
    QVERIFY2(std::holds_alternative<Scenario>(by_number), qPrintable(error_of(by_number)));
    QCOMPARE(value_of(std::get<Scenario>(by_number)), value);
    // Written as the name, and read back.
    const QJsonObject doc =
        QJsonDocument::fromJson(QByteArray::fromStdString(scenario_to_json(std::get<Scenario>(by_name))))
            .object();
    QCOMPARE(doc[group].toObject()[key].toString(), name);
    // A wrong name lists the allowed ones.
    const auto bad = scenario_from_json(head + "\"zigzag\"}}");
    QVERIFY(std::holds_alternative<std::string>(bad));
    const QString e = error_of(bad);
    QVERIFY2(e.contains(group + "." + key) && e.contains("zigzag") && e.contains(name), qPrintable(e));
    // And an override by name, as on the command line.
    Scenario s;
    QVERIFY(!apply_scenario_override(s, (group + "." + key + "=" + name).toStdString()));
    QCOMPARE(value_of(s), value);
    // A number out of range names the allowed names too.
    const auto out = apply_scenario_override(s, (group + "." + key + "=7").toStdString());
    QVERIFY2(out && QString::fromStdString(*out).contains(name), out ? out->c_str() : "accepted");
  }

  void refusalsNameTheirKey() {
    QFETCH(QString, doc);
    QFETCH(QStringList, expected);
    const auto r = scenario_from_json(doc.toStdString());
    QVERIFY2(std::holds_alternative<std::string>(r), "the document was accepted");
    const QString e = error_of(r);
    for (const QString& part : expected)
      QVERIFY2(e.contains(part), qPrintable(QString("'%1' lacks '%2'").arg(e, part)));
  }

  void everyProblemIsListed() {
    const auto r = scenario_from_json(R"({"format": "smc-workbench-scenario", "version": 2,
      "reference": {"ref_kind": "table"}, "load": {"condition": "profile"}})");
    const QString e = error_of(r);
    QVERIFY2(e.contains("reference table") && e.contains("load."), qPrintable(e));
  }

  void missingFileIsNamed() {
    const auto r = load_scenario_file("/nonexistent/dir/x.json");
    QVERIFY2(error_of(r).contains("/nonexistent/dir/x.json"), qPrintable(error_of(r)));
  }

  void overrides_data() {
    QTest::addColumn<QString>("assignment");
    QTest::addColumn<QString>("key");
    QTest::addColumn<double>("value");
    QTest::addRow("group.key") << "gains.hosm_W=9.5"
                               << "gains.hosm_W" << 9.5;
    QTest::addRow("exponent") << "sim.rk4_step_s=2.5e-6"
                              << "sim.rk4_step_s" << 2.5e-6;
    QTest::addRow("unique bare key") << "hosm_lambda=0.25"
                                     << "gains.hosm_lambda" << 0.25;
    QTest::addRow("infinity") << "R_c_Ohm=inf"
                              << "plant.R_c_Ohm" << kInf;
    QTest::addRow("reference kind by name") << "reference.ref_kind=smooth"
                                            << "reference.ref_kind" << 1.0;
  }
  void overrides() {
    QFETCH(QString, assignment);
    QFETCH(QString, key);
    QFETCH(double, value);
    Scenario s = paper_scenario();
    const Scenario before = s;
    const auto err = apply_scenario_override(s, assignment.toStdString());
    QVERIFY2(!err, err ? err->c_str() : "");
    QVERIFY(values_of(s).at(key.toStdString()) == value);
    const auto diff = value_differences(before, s);
    QCOMPARE(diff.size(), 1);  // nothing else moved
    QVERIFY(diff.front().startsWith(key + ":"));
  }

  void overrideOfAnAmbiguousKey() {
    // Find a key that two groups share; the tables may have none.
    std::map<std::string, QStringList> groups;
    const Scenario paper = paper_scenario();
    for_each_group(paper, [&](const char* group, auto table, const auto&) {
      for (const auto& row : table) groups[row.spec.key] << group;
    });
    for (const auto& [key, g] : groups) {
      if (g.size() < 2) continue;
      Scenario s = paper_scenario();
      const auto err = apply_scenario_override(s, key + "=1");
      QVERIFY(err.has_value());
      QVERIFY2(QString::fromStdString(*err).contains("ambiguous"), err->c_str());
      return;
    }
    QSKIP("no parameter key is shared by two groups");
  }

  void overrideOfTheController() {
    Scenario s = paper_scenario();
    QVERIFY(!apply_scenario_override(s, "controller=ppi"));
    QVERIFY(s.controller == control::ControllerKind::ppi);
    QVERIFY(value_differences(s, paper_scenario()).isEmpty());
    const auto err = apply_scenario_override(s, "controller=pid");
    QVERIFY(err && QString::fromStdString(*err).contains("pid"));
    QVERIFY(s.controller == control::ControllerKind::ppi);
  }

  void overrideOfTheConditionBringsItsPreset() {
    Scenario s = paper_scenario();
    QCOMPARE(s.load.T0_N_m, 0.0);
    QVERIFY(!apply_scenario_override(s, "load.condition=dcload"));
    QCOMPARE(s.load.condition, 2.0);
    QVERIFY(std::abs(s.load.T0_N_m - 0.25 * 14.96) < 1e-12);
    QCOMPARE(s.load.ripple_ratio, 0.1);
    // Then a value on top of it, as `--condition dcload --set load.T0_N_m=14.96` does.
    QVERIFY(!apply_scenario_override(s, "load.T0_N_m=14.96"));
    QCOMPARE(s.load.T0_N_m, 14.96);
    QCOMPARE(s.load.condition, 2.0);
    // Another condition: its preset replaces the DC load, including the T0 set above.
    QVERIFY(!apply_scenario_override(s, "condition=inertia"));
    QCOMPARE(s.load.T0_N_m, 0.0);
    QCOMPARE(s.load.J_added_kg_m2, 0.06);
  }

  void refusedOverridesChangeNothing_data() {
    QTest::addColumn<QString>("assignment");
    QTest::addColumn<QString>("expected");
    QTest::addRow("unknown key in a group") << "gains.hosm_X=1"
                                            << "gains.hosm_X";
    QTest::addRow("unknown bare key") << "nonsense=1"
                                      << "unknown parameter 'nonsense'";
    QTest::addRow("unknown group") << "motor.R_s_Ohm=1"
                                   << "motor";
    QTest::addRow("out of range") << "gains.hosm_W=-1"
                                  << "gains.hosm_W (W) = -1 is below the allowed range (0, 10000]";
    QTest::addRow("not a number") << "plant.R_s_Ohm=abc"
                                  << "plant.R_s_Ohm must be a number";
    QTest::addRow("NaN") << "plant.R_s_Ohm=nan"
                         << "plant.R_s_Ohm";
    QTest::addRow("no value") << "plant.R_s_Ohm="
                              << "plant.R_s_Ohm";
    QTest::addRow("no '='") << "plant.R_s_Ohm"
                            << "key=value";
    QTest::addRow("unknown condition") << "load.condition=heavy"
                                       << "heavy";
  }
  void refusedOverridesChangeNothing() {
    QFETCH(QString, assignment);
    QFETCH(QString, expected);
    Scenario s = paper_scenario(control::ControllerKind::sgn, LoadCondition::dc_load);
    const std::string before = scenario_to_json(s);
    const auto err = apply_scenario_override(s, assignment.toStdString());
    QVERIFY2(err.has_value(), "the assignment was accepted");
    QVERIFY2(QString::fromStdString(*err).contains(expected), err->c_str());
    QCOMPARE(scenario_to_json(s), before);
  }
};

QTEST_GUILESS_MAIN(TestScenarioIo)
#include "test_scenario_io.moc"
