#pragma once
// The workbench's simulations, one at a time: a queue of scenarios (Run, Run all, a session's runs
// to re-simulate, auto re-run's live runs) run by SimWorker, whose runs enter the RunFeed as every
// source's do.
//
// Inputs: push() (a scenario with how its run is shown), rerun_live() (auto re-run: the editor's
// scenario after an edit), stop_all(); `live_scenario`, asked when a replaced live run has ended:
// the editor's scenario if it is valid. Outputs: runStarted(id) / runFinished(id, end) / idle();
// a live run replaces the previous live run (baselines stay), keeping its number.
#include <QColor>
#include <QObject>
#include <deque>
#include <functional>
#include <optional>

#include "ui/sim_worker.h"

namespace smc::ui {

class PlotPanels;
class RunFeed;

class SimQueue : public QObject {
  Q_OBJECT
 public:
  struct Pending {
    model::Scenario scenario;
    bool live = false;
    QString name;
    QColor colour;
    bool baseline = false;
    bool visible = true;
  };
  /// plots may be null (held while a live run is replaced).
  SimQueue(RunFeed& feed, PlotPanels* plots, std::function<std::optional<model::Scenario>()> live_scenario,
           QObject* parent = nullptr);

  void push(Pending p);  ///< starts it at once when nothing runs
  /// Auto re-run: replaces the live run in progress (stopped, then re-run) or the one waiting,
  /// else queues a live run of `s`.
  void rerun_live(const model::Scenario& s);
  void stop_all();                        ///< stops the current run and drops the queue
  void drop_queued() { queue_.clear(); }  ///< the runs waiting; the current one goes on
  void set_pacing(Pacing p) { pacing_ = p; }
  void set_paused(bool paused) { worker_.set_paused(paused); }

  bool running() const { return worker_.running(); }
  bool queued() const { return !queue_.empty(); }
  int current() const { return current_; }       ///< the run in progress or the last one, -1 if none
  double t_begin_s() const { return t_begin_; }  ///< the current run's start time (its pre-roll)
  SimWorker& worker() { return worker_; }
  const SimWorker& worker() const { return worker_; }

 signals:
  void runStarted(int id);
  void runFinished(int id, const smc::ui::RunEnd& end);
  void idle();  ///< no run in progress and none queued

 private:
  void start_next();
  void on_finished(const RunEnd& end);

  RunFeed& feed_;
  PlotPanels* plots_;
  std::function<std::optional<model::Scenario>()> live_scenario_;
  SimWorker worker_;
  std::deque<Pending> queue_;
  Pacing pacing_ = Pacing::as_fast_as_possible;
  int current_ = -1;
  double t_begin_ = 0.0;
  bool rerun_pending_ = false;
};

}  // namespace smc::ui
