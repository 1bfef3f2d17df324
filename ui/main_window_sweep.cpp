// The Sweep, Tune and Identify docks in the window (issues 12 and 11, section 4 each): created here,
// tabbed with the Target dock, listed in the View menu; a clicked point's scenario is simulated with
// samples through the window's queue like any other run (SimQueue -> RunFeed); the Identify dock's
// "Tune on this model" opens the Tune dock with the identified scenario as its base; the Target panel
// plugs its target source and estimate upload into the Identify dock.
#include <QDockWidget>
#include <QScrollArea>

#include "ui/ident_dock.h"
#include "ui/main_window.h"
#include "ui/scenario_panel.h"
#include "ui/sweep_dock.h"
#include "ui/target_panel.h"
#include "ui/tune_dock.h"

namespace smc::ui {

void MainWindow::build_sweep() {
  auto* dock = new QDockWidget(tr("Sweep"), this);
  dock->setObjectName("sweepDock");
  auto* sweep = new SweepDock([this] { return panel_->scenario(); }, dock);
  dock->setWidget(sweep);  // it scrolls its definition itself
  addDockWidget(Qt::RightDockWidgetArea, dock);
  if (auto* target = findChild<QDockWidget*>("targetDock")) tabifyDockWidget(target, dock);
  dock->hide();  // opened from View > Sweep
  connect(sweep, &SweepDock::openRun, this,
          [this](const model::Scenario& s, const QString& name) { start(s, false, name); });
  auto* tune_dock = new QDockWidget(tr("Tune"), this);
  tune_dock->setObjectName("tuneDock");
  auto* tune_scroll = new QScrollArea(tune_dock);
  auto* tune = new TuneDock(panel_, tune_dock);
  tune_scroll->setWidget(tune);
  tune_scroll->setWidgetResizable(true);
  tune_dock->setWidget(tune_scroll);
  addDockWidget(Qt::RightDockWidgetArea, tune_dock);
  tabifyDockWidget(dock, tune_dock);
  tune_dock->hide();  // opened from View > Tune

  auto* ident_dock = new QDockWidget(tr("Identify"), this);
  ident_dock->setObjectName("identDock");
  auto* ident = new IdentDock(panel_, ident_dock);
  ident_dock->setWidget(ident);  // its pages scroll themselves
  addDockWidget(Qt::RightDockWidgetArea, ident_dock);
  tabifyDockWidget(tune_dock, ident_dock);
  ident_dock->hide();  // opened from View > Identify
  // The target source while the Target panel is connected with no hardware run of its own.
  if (TargetPanel* p = target_) {
    connect(
        p, &TargetPanel::identAvailabilityChanged, ident, [ident, p](bool available, const QString& label) {
          ident->set_target_source(available ? IdentDock::TargetSourceFactory(
                                                   [p](QString& why) { return p->make_ident_source(why); })
                                             : IdentDock::TargetSourceFactory(),
                                   label);
        });
    ident->set_estimate_uploader(
        [p](const model::Scenario& s, QString& why) { return p->upload_estimates(s, why); });
    connect(p, &TargetPanel::estimatesUploaded, ident, &IdentDock::estimates_uploaded);
  }
  connect(ident, &IdentDock::tuneOn, this, [tune, tune_dock](const model::Scenario& s) {
    tune->set_base_scenario(s, tr("the identified model (Identify dock)"));
    tune_dock->show();
    tune_dock->raise();
  });
}

}  // namespace smc::ui
