#pragma once
// `smc-link identify`'s plan (issue 11): the identification tests of a scenario as the host knows it,
// for hardware::IdentSession to run on a target.
//
// Inputs: the scenario the user knows (its drive, gains and reference; its plant is the one the
//   drive's estimates follow, not the target's), the test names (dc, ac, no_load, coast, in order),
//   the output folder.
// Output: an IdentPlan - the gains and the drive with the scenario's resolved estimates written once,
//   and per test its ident.* rows (ident.test set) and DIR/<test>/run.json's text: {"format":
//   "smc-link identification run", "version": 1, "test", "scenario"} with the scenario of the test
//   exactly as identify::ident_test_scenario() makes it for the simulator (so `smc-sim identify DIR`
//   replays each recording on the run the target made); or the error (an unknown or repeated test,
//   an invalid test scenario).
#include <string>
#include <variant>
#include <vector>

#include "hardware/ident_session.h"
#include "model/scenario.h"

namespace smc::app {

std::variant<hardware::IdentPlan, std::string> make_ident_plan(const model::Scenario& told,
                                                               const std::vector<std::string>& tests,
                                                               const std::string& out_dir);

/// `smc-link commission`'s plan: the commissioning tests (identify::kCommissionTests) of the scenario,
/// each as identify::commission_test_scenario() makes it for the simulator, recorded the same way.
std::variant<hardware::IdentPlan, std::string> make_commission_plan(const model::Scenario& told,
                                                                    const std::string& out_dir);

}  // namespace smc::app
