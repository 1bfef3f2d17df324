#include "ui/run_feed.h"

#include <algorithm>

#include "model/scenario.h"
#include "ui/plot_panels.h"
#include "ui/run_list_model.h"

namespace smc::ui {

std::vector<SourceChannel> all_sample_channels() {
  std::vector<SourceChannel> c;
  for (const auto& col : model::kSampleColumns)
    c.push_back({QString::fromLatin1(col.name), QString::fromLatin1(col.unit)});
  return c;
}

RunFeed::RunFeed(RunListModel& runs, PlotPanels* plots, QObject* parent)
    : QObject(parent), runs_(runs), plots_(plots) {
  connect(&runs_, &RunListModel::runAboutToBeRemoved, this, [this](int id) {
    for (auto it = current_.begin(); it != current_.end(); ++it)
      if (it->second == id) {
        auto* source = const_cast<SampleSource*>(it->first);
        current_.erase(it);
        source->stop();  // its runEnded finds no run: ignored
        return;
      }
  });
}

void RunFeed::add_source(SampleSource* source) {
  connect(source, &SampleSource::runBegun, this, [this, source](const RunStart& s) { begin(source, s); });
  connect(source, &SampleSource::samplesArrived, this,
          [this, source](const std::vector<model::Sample>& b) { append(source, b); });
  connect(source, &SampleSource::runEnded, this, [this, source](const RunEnd& e) { end(source, e); });
  connect(source, &QObject::destroyed, this, [this, source] { current_.erase(source); });
}

int RunFeed::run_of(const SampleSource* source) const {
  const auto it = current_.find(source);
  return it == current_.end() ? -1 : it->second;
}

void RunFeed::follow(const Run& r) {
  if (!plots_) return;
  // The scenario's span; a recording may hold more than its scenario's duration.
  const double t_hi = std::max(r.scenario.sim.duration_s, r.samples.empty() ? 0.0 : r.samples.back().t_s);
  plots_->follow(std::min(0.0, model::start_time_s(r.scenario)), t_hi);
}

int RunFeed::begin(SampleSource* source, RunStart start) {
  start.run.complete = false;
  const int id = runs_.add(std::move(start.run));  // runAdded: the plots get the run
  current_[source] = id;
  if (const Run* r = runs_.find(id); r && plots_) {
    plots_->set_phi(r->scenario.gains.slot_phi_rad_per_s);
    follow(*r);
  }
  emit runBegun(source, id);
  return id;
}

void RunFeed::append(SampleSource* source, const std::vector<model::Sample>& batch) {
  const int id = run_of(source);
  Run* r = runs_.find(id);
  if (!r || batch.empty()) return;  // deleted while running: its source is being stopped
  r->samples.insert(r->samples.end(), batch.begin(), batch.end());
  if (plots_) {
    plots_->append(id, batch);
    plots_->release_replots();  // a live re-run's picture is held until its first samples
    follow(*r);
  }
  emit samplesAdded(source, id, batch);
}

void RunFeed::end(SampleSource* source, const RunEnd& e) {
  const int id = run_of(source);
  current_.erase(source);
  if (plots_) plots_->release_replots();
  Run* r = runs_.find(id);
  if (!r) return;
  r->metrics = e.metrics ? *e.metrics : metrics_of(r->scenario, r->samples);
  r->end = e.end;
  r->end_reason = e.reason;
  runs_.mark_complete(id);  // refreshes the metrics table and cursors
  emit runEnded(source, id, e);
  // The run's last samples drawn now, not after the repaint of the tables the end refreshed
  // (coalesced with the last batch's queued replot: one frame).
  if (plots_) plots_->flush_replots();
}

}  // namespace smc::ui
