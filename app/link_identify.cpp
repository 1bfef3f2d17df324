#include "app/link_identify.h"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>

#include "app/link_cli.h"
#include "control/vector_control.h"
#include "hardware/protocol/params.h"
#include "identify/commission.h"
#include "identify/identify.h"
#include "model/scenario_io.h"

namespace smc::app {

namespace {

// One test of a plan: its ident.* rows and run, and DIR/<test>/run.json's text.
hardware::IdentTestPlan test_plan(const std::string& name, const model::Scenario& s) {
  hardware::IdentTestPlan t;
  t.name = QString::fromStdString(name);
  protocol::ParamSet p;
  p.ident = s.ident;
  t.params = hardware::table_assignments(p, protocol::ParamTable::ident);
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
QVector<hardware::ParamAssignment> common_params(const model::Scenario& told) {
  protocol::ParamSet common;
  common.gains = told.gains;
  common.drive = model::effective_drive(told);
  return hardware::param_assignments(common, true, true, false);
}

}  // namespace

std::variant<hardware::IdentPlan, std::string> make_commission_plan(const model::Scenario& told,
                                                                    const std::string& out_dir) {
  using Result = std::variant<hardware::IdentPlan, std::string>;
  hardware::IdentPlan plan;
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

std::variant<hardware::IdentPlan, std::string> make_ident_plan(const model::Scenario& told,
                                                               const std::vector<std::string>& tests,
                                                               const std::string& out_dir) {
  using Result = std::variant<hardware::IdentPlan, std::string>;
  hardware::IdentPlan plan;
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

using namespace smc::hardware;

namespace {

// Runs the plan's tests one after the other (hardware::IdentSession); `finished` gives the exit code
// once every test is recorded. A failure: 3 when the last test only missed samples, 1 otherwise.
int run_plan(const LinkArgs& a, const char* command, const IdentPlan& plan,
             std::function<int(const QVector<IdentTestResult>&)> finished) {
  return with_link(a, [command, plan, finished](TargetLink& l, auto done) {
    auto* session = new IdentSession(l, &l);  // deleted with the link
    QObject::connect(session, &IdentSession::test_started, [](int i, int n, const QString& name) {
      std::fprintf(stderr, "smc-link: test %s (%d of %d)\n", qPrintable(name), i + 1, n);
    });
    QObject::connect(session, &IdentSession::test_finished, [](int, const IdentTestResult& r) {
      std::printf("test %s: %s, %llu samples -> %s\n", qPrintable(r.name), qPrintable(r.summary.end),
                  static_cast<unsigned long long>(r.summary.samples), qPrintable(r.dir));
    });
    QObject::connect(session, &IdentSession::finished,
                     [finished, done](const QVector<IdentTestResult>& r) { done(finished(r)); });
    QObject::connect(
        session, &IdentSession::failed,
        [command, done](const QString& why, const QVector<IdentTestResult>& r) {
          std::fprintf(stderr, "smc-link: %s stopped: %s\n", command, qPrintable(why));
          for (const auto& t : r)
            std::fprintf(stderr, "smc-link: kept %s (%s, %llu samples)\n", qPrintable(t.dir),
                         qPrintable(t.summary.end), static_cast<unsigned long long>(t.summary.samples));
          const bool only_missing = !r.isEmpty() && !r.back().summary.complete() &&
                                    (r.back().summary.end.startsWith(QLatin1String("completed")) ||
                                     r.back().summary.end.startsWith(QLatin1String("stopped"))) &&
                                    r.back().summary.recording_error.isEmpty();
          done(only_missing ? kExitIncomplete : 1);
        });
    session->start(plan);
  });
}

}  // namespace

// `identify`: the tests one after the other; exit 0 when every test is recorded complete, 3 when one
// ended with samples missing, 1 for a fault, a refusal or a lost link.
int link_identify(const LinkArgs& a) {
  const auto s = resolve_scenario(a.scenario);
  if (!s) return 2;
  auto made = make_ident_plan(*s, a.tests, a.out);
  if (const auto* e = std::get_if<std::string>(&made)) {
    std::fprintf(stderr, "smc-link: %s\n", e->c_str());
    return 2;
  }
  const IdentPlan plan = std::get<IdentPlan>(std::move(made));
  return run_plan(a, "identify", plan, [plan](const QVector<IdentTestResult>& r) {
    std::printf("recorded %lld tests in %s; fit them with: smc-sim identify %s --out FIT\n",
                static_cast<long long>(r.size()), qPrintable(plan.out_dir), qPrintable(plan.out_dir));
    return 0;
  });
}

// `commission`: the commissioning tests recorded as `identify` records its tests, then the verdicts
// (identify/commission.h): DIR/commission.json and a table; exit 0 every check passes, 1 a check
// fails or is inconclusive (or a test failed), 2 bad input, 3 a test missed samples.
int link_commission(const LinkArgs& a) {
  const auto s = resolve_scenario(a.scenario);
  if (!s) return 2;
  auto made = make_commission_plan(*s, a.out);
  if (const auto* e = std::get_if<std::string>(&made)) {
    std::fprintf(stderr, "smc-link: %s\n", e->c_str());
    return 2;
  }
  const IdentPlan plan = std::get<IdentPlan>(std::move(made));
  return run_plan(a, "commission", plan, [plan](const QVector<IdentTestResult>&) {
    const identify::CommissionReport r = identify::commission_folder(plan.out_dir.toStdString());
    if (!r.error.empty()) {
      std::fprintf(stderr, "smc-link: %s\n", r.error.c_str());
      return 1;
    }
    std::printf("%s", identify::commission_table(r.checks).c_str());
    std::printf("wrote %s/commission.json\n", qPrintable(plan.out_dir));
    return identify::all_pass(r.checks) ? 0 : 1;
  });
}

// `upload-estimates`: the scenario's drive estimates (as its drive resolves them: from the plant when
// sim.estimates_follow_plant, which smc-sim identify's scenario.json has) written with read-back;
// TargetLink::apply_params restores every value written when one is refused or reads back otherwise.
int link_upload_estimates(const LinkArgs& a) {
  const auto s = resolve_scenario(a.scenario);
  if (!s) return 2;
  protocol::ParamSet set;
  set.drive = model::effective_drive(*s);
  QVector<ParamAssignment> values;
  for (const auto& v : table_assignments(set, protocol::ParamTable::drive))
    if (QString::fromLatin1(protocol::param_spec(v.id)->key).startsWith(QLatin1String("est_")))
      values.push_back(v);
  const control::CurrentLoopGains g = control::derive_current_loop(set.drive);
  return with_link(a, [values, g](TargetLink& l, auto done) {
    QObject::connect(&l, &TargetLink::upload_finished, [values, g, done](const UploadResult& r) {
      report_upload(r);
      if (!r.ok) return done(1);
      for (const auto& v : values) std::printf("%s = %.9g\n", protocol::param_spec(v.id)->key, v.value);
      std::printf(
          "current loop (derived on the target): Kp %.6g V/A, Ki %.6g V/(A s), slip gain Rr^/Lr^ %.6g 1/s\n",
          static_cast<double>(g.Kp_V_per_A), static_cast<double>(g.Ki_V_per_A_s),
          static_cast<double>(g.slip_gain_per_s));
      done(0);
    });
    l.apply_params(values);
  });
}

}  // namespace smc::app
