#pragma once
// The Identify dock's source on the workbench's connected target (issue 11 section 4): the
// identification tests run by hardware::IdentSession over the Target panel's TargetLink.
//
// Inputs: an IdentRequest (the tests in order, the scenario as the user knows it), the link through a
//   TargetLinkHandle, the folder for the recordings. The plan is hardware::make_ident_plan's, the one
//   `smc-link identify` runs: the gains and drive written with read-back, then per test its ident.*
//   rows and a run the target ends itself.
// Outputs, to the IdentSink on the dock's worker thread: each test's start (with the length of its
//   scenario), its telemetry as it arrives (ui/telemetry_samples.h's mapping, t from the test's
//   start), and, once the run is complete, the RecordedRun read back from DIR/<test>/ (recording.csv
//   with the run.json the session wrote: what `smc-sim identify DIR` and the dock's folder source
//   read, so the folder can be re-fitted later). acquire() returns empty when every test is recorded,
//   else the session's reason (a refused write, a fault, a lost link, missing samples) with the folder.
// Threading: the session is created in the link's thread (TargetLinkHandle::call, queued) and lives
//   there; its signals and the telemetry are handed to the worker through a mutex-guarded queue; the
//   worker waits on a condition variable (never the UI thread). stop_requested() cancels the session
//   (its run stops, the recording so far is kept); acquire() then returns within a few seconds even if
//   the link never answers. The session is a child of the TargetLink, so closing the panel (the link's
//   thread ends) ends the acquisition too.
#include <QObject>
#include <QString>
#include <functional>
#include <memory>
#include <mutex>

#include "ui/ident_source.h"

namespace smc::hardware {
class LinkThread;
class TargetLink;
}  // namespace smc::hardware

namespace smc::ui {

/// The Target panel's LinkThread for code on other threads: call() posts to the link's thread while
/// the panel lives and refuses once close() was called (the panel's destructor, before the
/// LinkThread goes); post_ui() likewise runs a function on the panel's (UI) thread.
class TargetLinkHandle {
 public:
  TargetLinkHandle(hardware::LinkThread* link, QObject* ui) : link_(link), ui_(ui) {}
  bool call(std::function<void(hardware::TargetLink&)> fn);
  bool post_ui(std::function<void()> fn);
  void close();

 private:
  std::mutex mutex_;
  hardware::LinkThread* link_;  // guarded by mutex_
  QObject* ui_;                 // guarded by mutex_
};

class TargetIdentSource : public IdentSource {
 public:
  /// `on_end` runs on the panel's thread once acquire() has returned (the panel's busy flag).
  TargetIdentSource(std::shared_ptr<TargetLinkHandle> link, std::string out_dir,
                    std::function<void()> on_end);
  ~TargetIdentSource() override;
  std::string acquire(const IdentRequest& request, IdentSink& sink) override;
  std::string recordings_dir() const override { return out_dir_; }

 private:
  struct Shared;
  std::string run(const IdentRequest& request, IdentSink& sink);

  std::shared_ptr<TargetLinkHandle> link_;
  std::string out_dir_;
  std::function<void()> on_end_;
};

}  // namespace smc::ui
