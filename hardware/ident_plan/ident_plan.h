#pragma once
// The identification tests of a scenario as a plan for a target (issue 11), and the drive estimates
// of an identified scenario as parameter writes: the one place `smc-link identify` /
// `smc-link upload-estimates` and the workbench's Identify dock (ui/target_ident_source.h) build them.
// Its own library (smc_ident_plan): it needs the identification's test scenarios (identify/) on top
// of the host driver (hardware/), which does not depend on identify/.
//
// make_ident_plan - inputs: the scenario the user knows (its drive, gains and reference; its plant is
//   the one the drive's estimates follow, not the target's), the test names (dc, ac, no_load, coast, in
//   order), the output folder. Output: an IdentPlan - the gains and the drive with the scenario's
//   resolved estimates written once, and per test its ident.* rows (ident.test set) and
//   DIR/<test>/run.json's text: {"format": "smc-link identification run", "version": 1, "test",
//   "scenario"} with the scenario of the test exactly as identify::ident_test_scenario() makes it for
//   the simulator (so `smc-sim identify DIR` replays each recording on the run the target made); or
//   the error (an unknown or repeated test, an invalid test scenario).
// estimate_assignments - input: a scenario (e.g. `smc-sim identify`'s scenario.json, or the dock's
//   identified one). Output: its drive.est_* as its drive resolves them (model::effective_drive: from
//   the plant when sim.estimates_follow_plant), for TargetLink::apply_params (read-back, all or
//   nothing), and the current-loop gains the target derives from them.
#include <QVector>
#include <string>
#include <variant>
#include <vector>

#include "control/vector_control.h"
#include "hardware/ident_session.h"
#include "model/scenario.h"

namespace smc::hardware {

std::variant<IdentPlan, std::string> make_ident_plan(const model::Scenario& told,
                                                     const std::vector<std::string>& tests,
                                                     const std::string& out_dir);

/// `smc-link commission`'s plan: the commissioning tests (identify::kCommissionTests) of the scenario,
/// each as identify::commission_test_scenario() makes it for the simulator, recorded the same way.
std::variant<IdentPlan, std::string> make_commission_plan(const model::Scenario& told,
                                                          const std::string& out_dir);

struct EstimateUpload {
  QVector<ParamAssignment> values;    ///< drive.est_*, in table order
  control::CurrentLoopGains derived;  ///< Kp, Ki and the slip gain the target derives from them
};
EstimateUpload estimate_assignments(const model::Scenario& s);

}  // namespace smc::hardware
