// smc-link's identification commands (issue 11): identify, commission and upload-estimates, on the
// plans of hardware/ident_plan (shared with the workbench's Identify dock).
#include <cstdio>
#include <functional>

#include "app/link_cli.h"
#include "hardware/ident_plan/ident_plan.h"
#include "hardware/protocol/params.h"
#include "identify/commission.h"

namespace smc::app {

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
  const EstimateUpload up = estimate_assignments(*s);
  const QVector<ParamAssignment> values = up.values;
  const control::CurrentLoopGains g = up.derived;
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
