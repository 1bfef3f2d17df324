#include "app/link_identify.h"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "app/link_cli.h"
#include "control/vector_control.h"
#include "hardware/protocol/params.h"
#include "identify/identify.h"
#include "model/scenario_io.h"

namespace smc::app {

std::variant<hardware::IdentPlan, std::string> make_ident_plan(const model::Scenario& told,
                                                               const std::vector<std::string>& tests,
                                                               const std::string& out_dir) {
  using Result = std::variant<hardware::IdentPlan, std::string>;
  hardware::IdentPlan plan;
  plan.out_dir = QString::fromStdString(out_dir);
  // The drive's estimates as the host's scenario resolves them: what the run.json scenarios say the
  // drive used (SimBackend and the firmware use what was written).
  protocol::ParamSet common;
  common.gains = told.gains;
  common.drive = model::effective_drive(told);
  plan.common = hardware::param_assignments(common, true, true, false);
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
    plan.tests.push_back(std::move(t));
  }
  if (plan.tests.empty()) return Result{"--tests: no test given"};
  return Result{std::move(plan)};
}

using namespace smc::hardware;

// `identify`: the tests one after the other (hardware::IdentSession); exit 0 when every test is
// recorded complete, 3 when one ended with samples missing, 1 for a fault, a refusal or a lost link.
int link_identify(const LinkArgs& a) {
  const auto s = resolve_scenario(a.scenario);
  if (!s) return 2;
  auto made = make_ident_plan(*s, a.tests, a.out);
  if (const auto* e = std::get_if<std::string>(&made)) {
    std::fprintf(stderr, "smc-link: %s\n", e->c_str());
    return 2;
  }
  const IdentPlan plan = std::get<IdentPlan>(std::move(made));
  return with_link(a, [plan](TargetLink& l, auto done) {
    auto* session = new IdentSession(l, &l);  // deleted with the link
    QObject::connect(session, &IdentSession::test_started, [](int i, int n, const QString& name) {
      std::fprintf(stderr, "smc-link: test %s (%d of %d)\n", qPrintable(name), i + 1, n);
    });
    QObject::connect(session, &IdentSession::test_finished, [](int, const IdentTestResult& r) {
      std::printf("test %s: %s, %llu samples -> %s\n", qPrintable(r.name), qPrintable(r.summary.end),
                  static_cast<unsigned long long>(r.summary.samples), qPrintable(r.dir));
    });
    QObject::connect(session, &IdentSession::finished, [plan, done](const QVector<IdentTestResult>& r) {
      std::printf("recorded %lld tests in %s; fit them with: smc-sim identify %s --out FIT\n",
                  static_cast<long long>(r.size()), qPrintable(plan.out_dir), qPrintable(plan.out_dir));
      done(0);
    });
    QObject::connect(
        session, &IdentSession::failed, [done](const QString& why, const QVector<IdentTestResult>& r) {
          std::fprintf(stderr, "smc-link: identify stopped: %s\n", qPrintable(why));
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
