#include "ui/target_run_source.h"

#include <utility>

namespace smc::ui {
namespace {
constexpr int kFlushIntervalMs = 30;  // as SimWorker's drain: one plot update per frame at most
}

TargetRunSource::TargetRunSource(const hardware::TargetLink* link, std::function<void()> stop_link,
                                 QObject* parent)
    : SampleSource(parent), stop_link_(std::move(stop_link)) {
  connect(link, &hardware::TargetLink::handshake_done, this, &TargetRunSource::on_handshake);
  connect(link, &hardware::TargetLink::run_started, this, &TargetRunSource::on_run_started);
  connect(link, &hardware::TargetLink::telemetry_received, this, &TargetRunSource::on_telemetry);
  connect(link, &hardware::TargetLink::run_finished, this, &TargetRunSource::on_run_finished);
  flush_timer_.setInterval(kFlushIntervalMs);
  connect(&flush_timer_, &QTimer::timeout, this, &TargetRunSource::flush);
}

void TargetRunSource::expect(const model::Scenario& s, int decimation) {
  scenario_ = s;
  decimation_ = std::max(1, decimation);
  t0_s_ = model::start_time_s(s);
  expecting_ = true;
}

void TargetRunSource::stop() {
  stop_link_();
}

void TargetRunSource::on_handshake(const hardware::TargetInfo& info,
                                   const QVector<hardware::ChannelInfo>& channels) {
  tick_Hz_ = static_cast<double>(info.tick_Hz);
  mapping_ = map_channels(channels);
  channels_.clear();
  for (qsizetype k = 0; k < channels.size(); ++k)
    if (mapping_.channels[static_cast<std::size_t>(k)].field)
      channels_.push_back({channels[k].name, channels[k].unit});
}

void TargetRunSource::fail_start(const QString& why) {
  if (active_) return;
  expecting_ = false;
  RunStart start;
  start.run.scenario = scenario_;
  start.run.hardware = true;
  start.run.name =
      QStringLiteral("HW %1 %2")
          .arg(QString::fromUtf8(control::controller_name(scenario_.controller)), key_gains_label(scenario_));
  start.channels = channels_;
  emit runBegun(start);
  RunEnd end;
  end.end = model::RunOutcome::End::stopped;
  end.reason = tr("failed to start: %1").arg(why);
  emit runEnded(end);
}

void TargetRunSource::on_run_started(std::uint64_t tick) {
  if (!std::exchange(expecting_, false)) return;  // not the panel's run
  const model::Scenario& s = scenario_;
  RunStart start;
  start.run.scenario = s;
  start.run.hardware = true;
  start.run.name = QStringLiteral("HW %1 %2")
                       .arg(QString::fromUtf8(control::controller_name(s.controller)), key_gains_label(s));
  start.run.samples.reserve(static_cast<std::size_t>(s.sim.duration_s * tick_Hz_ / decimation_) + 64);
  start.channels = channels_;
  tick0_ = tick;  // the tick of the run's first sample (the START_RUN answer is sent before it)
  pending_.clear();
  active_ = true;
  flush_timer_.start();
  emit runBegun(start);
}

void TargetRunSource::on_telemetry(const hardware::TelemetryBlock& block) {
  if (!active_) return;  // a late frame of a run already finished
  append_samples(mapping_, block, tick0_, tick_Hz_, t0_s_, pending_);
}

void TargetRunSource::flush() {
  if (pending_.empty()) return;
  emit samplesArrived(pending_);
  pending_.clear();
}

void TargetRunSource::on_run_finished(const hardware::RunSummary& summary) {
  if (!active_) return;
  flush();
  flush_timer_.stop();
  active_ = false;
  RunEnd end;
  if (summary.end != QLatin1String("completed")) {
    end.end = model::RunOutcome::End::stopped;  // kept, with what ended it
    end.reason = summary.end;
  }
  emit runEnded(end);
}

}  // namespace smc::ui
