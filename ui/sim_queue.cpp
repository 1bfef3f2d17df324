#include "ui/sim_queue.h"

#include <QRegularExpression>

#include "ui/plot_panels.h"
#include "ui/run_feed.h"
#include "ui/run_list_model.h"

namespace smc::ui {

SimQueue::SimQueue(RunFeed& feed, PlotPanels* plots,
                   std::function<std::optional<model::Scenario>()> live_scenario, QObject* parent)
    : QObject(parent), feed_(feed), plots_(plots), live_scenario_(std::move(live_scenario)) {
  feed_.add_source(&worker_);  // first: on_finished sees the run already completed by the feed
  connect(&worker_, &SampleSource::runEnded, this, &SimQueue::on_finished);
}

void SimQueue::push(Pending p) {
  queue_.push_back(std::move(p));
  if (!worker_.running()) start_next();
}

void SimQueue::rerun_live(const model::Scenario& s) {
  const Run* r = feed_.runs().find(current_);
  if (worker_.running() && r && r->live) {  // replace the live run in progress
    rerun_pending_ = true;
    worker_.stop();
    return;
  }
  for (auto& p : queue_)
    if (p.live) {  // a live run already waits behind another run: it takes the latest scenario
      p.scenario = s;
      return;
    }
  push({s, true, {}, {}});
}

void SimQueue::stop_all() {
  queue_.clear();
  rerun_pending_ = false;
  worker_.stop();
}

void SimQueue::start_next() {
  if (queue_.empty()) {
    emit idle();
    return;
  }
  Pending p = std::move(queue_.front());
  queue_.pop_front();
  RunListModel& runs = feed_.runs();
  if (p.live) {                          // a live run replaces the previous live run; baselines stay
    if (plots_) plots_->hold_replots();  // until its first samples or its end (RunFeed)
    std::vector<int> old;
    for (const auto& r : runs.runs())
      if (r->live && !r->baseline) {
        old.push_back(r->id);
        // The replacement keeps the number of the run it replaces ("#2 hosm"): re-runs of one
        // live edit do not use up run numbers. A name the user gave is not reused.
        static const QRegularExpression automatic(QStringLiteral("^(#\\d+) (\\S+)$"));
        const auto m = automatic.match(r->name);
        if (p.name.isEmpty() && m.hasMatch() &&
            m.captured(2) == QString::fromUtf8(control::controller_name(r->scenario.controller)))
          p.name = m.captured(1) + ' ' + QString::fromUtf8(control::controller_name(p.scenario.controller));
      }
    for (int id : old) runs.remove(id);
  }
  RunStart st;
  Run& run = st.run;
  run.scenario = p.scenario;
  run.live = p.live;
  run.name = p.name;
  run.colour = p.colour;
  run.baseline = p.baseline;
  run.visible = p.visible;
  run.samples.reserve(
      static_cast<std::size_t>(p.scenario.sim.duration_s * p.scenario.drive.f_current_Hz /
                               (p.scenario.drive.position_divider * p.scenario.sim.output_divider)) +
      16);
  st.channels = all_sample_channels();
  t_begin_ = model::start_time_s(p.scenario);
  worker_.start(st, pacing_);  // runBegun: the feed adds the run
  current_ = feed_.run_of(&worker_);
  emit runStarted(current_);
}

void SimQueue::on_finished(const RunEnd& end) {
  const int id = current_;  // the feed has completed it (or it was deleted while running)
  RunListModel& runs = feed_.runs();
  if (const Run* r = runs.find(id))
    if (rerun_pending_ && r->live && r->end == model::RunOutcome::End::stopped) runs.remove(id);
  if (rerun_pending_) {
    rerun_pending_ = false;
    if (auto s = live_scenario_()) queue_.push_front({*s, true, {}, {}});
  }
  emit runFinished(id, end);
  start_next();
}

}  // namespace smc::ui
