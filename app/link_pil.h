#pragma once
// `smc-link pil`: processor-in-the-loop runs against a target, compared with the all-host simulation.
//
// Inputs:  an endpoint, a scenario (or the paper's four controllers with --paper), a duration.
// Outputs: per run, on stdout: max |delta theta| (plant angle), max |delta i*_qse|, the metrics of
//          both runs and their difference, the round-trip time per step; optionally DIR/pil-NAME.csv
//          with both runs' theta and i*_qse. Exit code 0 when every run completed, 1 otherwise.
#include <string>

#include "app/scenario_args.h"

namespace smc::app {

struct PilArgs {
  std::string endpoint;
  ScenarioArgs scenario;
  bool paper = false;       ///< the paper's hosm, sgn, slotine, ppi, one after the other
  double duration_s = 0.0;  ///< > 0: replaces sim.duration_s
  std::string out;          ///< directory for the comparison CSVs (empty: none)
};

int run_pil(const PilArgs& a);

}  // namespace smc::app
