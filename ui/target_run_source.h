#pragma once
// The run bookkeeping of a hardware run, apart from the Target dock's widgets: a SampleSource
// (ui/sample_source.h) over a TargetLink's run signals.
//
// Inputs: the link's handshake_done (the channel list -> the Sample mapping, ui/telemetry_samples.h),
// run_started (the run's first tick), telemetry_received, run_finished (queued signals of the link's
// thread); begin() with the scenario and decimation of a run just requested. Outputs: runBegun (a
// hardware run "HW <controller> <gains>" of that scenario), samplesArrived every 30 ms while it runs,
// runEnded (completed, or the summary's end as the reason: "fault: ...", "link lost: ..."); the
// metrics are then computed from the samples as for a simulated run. stop() asks the link to stop.
#include <QTimer>
#include <functional>
#include <vector>

#include "hardware/target_link.h"
#include "model/scenario.h"
#include "ui/sample_source.h"
#include "ui/telemetry_samples.h"

namespace smc::ui {

class TargetRunSource : public SampleSource {
  Q_OBJECT
 public:
  /// `stop_link`: posts a STOP to the link (the link lives in another thread).
  TargetRunSource(const hardware::TargetLink* link, std::function<void()> stop_link,
                  QObject* parent = nullptr);

  /// The run the link was just asked to start: its scenario (its pre-roll is t = 0 of the run) and
  /// decimation. The run itself begins at the link's run_started; a run nobody expected (the
  /// Identify dock's tests, ui/target_ident_source.h) is not a hardware run of the list.
  void expect(const model::Scenario& s, int decimation);
  /// The run requested by expect() did not start (refused, link lost first): it enters the run
  /// list all the same, empty, ended "failed to start: <why>", so the attempt and its reason stay.
  void fail_start(const QString& why);
  bool running() const override { return active_; }
  void stop() override;
  const ChannelMapping& mapping() const { return mapping_; }

 private:
  void on_handshake(const hardware::TargetInfo& info, const QVector<hardware::ChannelInfo>& channels);
  void on_run_started(std::uint64_t tick);
  void on_telemetry(const hardware::TelemetryBlock& block);
  void on_run_finished(const hardware::RunSummary& summary);
  void flush();

  std::function<void()> stop_link_;
  ChannelMapping mapping_;
  std::vector<SourceChannel> channels_;  ///< the mapped channels
  double tick_Hz_ = 0.0;
  model::Scenario scenario_;  ///< as it was when the run was started
  int decimation_ = 1;
  bool active_ = false;
  bool expecting_ = false;  ///< expect() was called and its run has not begun or failed yet
  std::uint64_t tick0_ = 0;
  double t0_s_ = 0.0;
  std::vector<model::Sample> pending_;
  QTimer flush_timer_;
};

}  // namespace smc::ui
