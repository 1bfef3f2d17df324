#pragma once
// One run in the workbench: its scenario (the regeneration recipe), its samples and metrics, and
// how it is shown (colour, visibility, baseline, live).
#include <QColor>
#include <QString>
#include <vector>

#include "model/closed_loop.h"
#include "model/metrics.h"
#include "model/sample.h"
#include "model/scenario.h"

namespace smc::ui {

struct Run {
  int id = 0;
  QString name;
  model::Scenario scenario;
  std::vector<model::Sample> samples;
  model::Metrics metrics;
  bool complete = false;  ///< finished (metrics valid)
  model::RunOutcome::End end = model::RunOutcome::End::completed;
  QColor colour;
  bool visible = true;
  bool baseline = false;
  bool live = false;      ///< made by auto re-run; replaced by the next edit
  bool stale = false;     ///< live, but the editor no longer holds its scenario (invalid or uncommitted edit)
  bool hardware = false;  ///< telemetry of a target (TargetPanel), not a simulation
  QString end_reason;     ///< hardware: how it ended if not completed ("fault: ...", "link lost: ...")
};

/// "nominal", "high inertia", "DC load 3.74 N m", "profile".
QString condition_label(const model::Scenario& s);
/// The gains that matter for the run's controller, e.g. "W=8 lambda=0.1 beta=1".
QString key_gains_label(const model::Scenario& s);
/// What differs in `s` from `ref`, e.g. "W 8 -> 12, lambda 0.1 -> 0.2, controller hosm -> sgn":
/// the controller, the gains that apply to s's controller, the load condition, friction, the
/// reference kind, the duration. Empty when none does.
QString differences(const model::Scenario& s, const model::Scenario& ref);
/// The values of those that differ, for a legend: "W=12 lambda=0.2". Empty when none does.
QString difference_values(const model::Scenario& s, const model::Scenario& ref);
/// The metrics of a complete sample record, exactly as model::run_scenario computes them.
model::Metrics metrics_of(const model::Scenario& s, const std::vector<model::Sample>& samples);

}  // namespace smc::ui
