#include "hardware/ident_plan/ident_plan.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "hardware/protocol/params.h"
#include "identify/commission.h"
#include "identify/identify.h"
#include "model/scenario_io.h"

namespace smc::hardware {

namespace {

// One test of a plan: its ident.* rows and run, and DIR/<test>/run.json's text.
IdentTestPlan test_plan(const std::string& name, const model::Scenario& s) {
  IdentTestPlan t;
  t.name = QString::fromStdString(name);
  protocol::ParamSet p;
  p.ident = s.ident;
  t.params = table_assignments(p, protocol::ParamTable::ident);
  t.run.controller = s.controller;
  t.run.reference = s.reference;
  nlohmann::ordered_json doc;
  doc["format"] = "smc-link identification run";
  doc["version"] = 1;
  doc["test"] = name;
  doc["scenario"] = nlohmann::ordered_json::parse(model::scenario_to_json(s));
  t.run_json = QByteArray::fromStdString(doc.dump(4));
  return t;
}

// The gains and the drive (estimates resolved as the host's scenario does), written once.
QVector<ParamAssignment> common_params(const model::Scenario& told) {
  protocol::ParamSet common;
  common.gains = told.gains;
  common.drive = model::effective_drive(told);
  return param_assignments(common, true, true, false);
}

}  // namespace

std::variant<IdentPlan, std::string> make_commission_plan(const model::Scenario& told,
                                                          const std::string& out_dir) {
  using Result = std::variant<IdentPlan, std::string>;
  IdentPlan plan;
  plan.out_dir = QString::fromStdString(out_dir);
  for (const auto test : identify::kCommissionTests) {
    const model::Scenario s = identify::commission_test_scenario(told, test);
    const char* name = control::kCommissionTestNames.names[static_cast<int>(test)];
    if (const auto errors = model::validate_scenario(s); !errors.empty())
      return Result{std::string("test ") + name + ": " + errors.front()};
    plan.tests.push_back(test_plan(name, s));
  }
  // The drive as the tests' scenario has it (encoder lines resolved as the user knows them).
  plan.common = common_params(identify::commission_test_scenario(told, identify::kCommissionTests[0]));
  return Result{std::move(plan)};
}

std::variant<IdentPlan, std::string> make_ident_plan(const model::Scenario& told,
                                                     const std::vector<std::string>& tests,
                                                     const std::string& out_dir) {
  using Result = std::variant<IdentPlan, std::string>;
  IdentPlan plan;
  plan.out_dir = QString::fromStdString(out_dir);
  // The drive's estimates as the host's scenario resolves them: what the run.json scenarios say the
  // drive used (SimBackend and the firmware use what was written).
  plan.common = common_params(told);
  for (std::size_t i = 0; i < tests.size(); ++i) {
    const std::string& name = tests[i];
    std::size_t k = 1;
    while (k < control::kIdentTestNames.count && name != control::kIdentTestNames.names[k]) ++k;
    if (k >= control::kIdentTestNames.count)
      return Result{"--tests: '" + name + "' is not a test (dc, ac, no_load, coast)"};
    if (std::find(tests.begin(), tests.begin() + static_cast<long>(i), name) !=
        tests.begin() + static_cast<long>(i))
      return Result{"--tests: '" + name + "' is given twice (its folder would be written over)"};
    const model::Scenario s = identify::ident_test_scenario(told, static_cast<control::IdentTest>(k));
    if (const auto errors = model::validate_scenario(s); !errors.empty())
      return Result{"test " + name + ": " + errors.front()};
    plan.tests.push_back(test_plan(name, s));
  }
  if (plan.tests.empty()) return Result{"--tests: no test given"};
  return Result{std::move(plan)};
}

EstimateUpload estimate_assignments(const model::Scenario& s) {
  protocol::ParamSet set;
  set.drive = model::effective_drive(s);
  EstimateUpload out;
  for (const auto& v : table_assignments(set, protocol::ParamTable::drive))
    if (QString::fromLatin1(protocol::param_spec(v.id)->key).startsWith(QLatin1String("est_")))
      out.values.push_back(v);
  out.derived = control::derive_current_loop(set.drive);
  return out;
}

}  // namespace smc::hardware
