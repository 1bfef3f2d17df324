#pragma once
// Where the Identify dock's recordings come from (issue 11 section 4): the seam between the dock's
// worker (ui/ident_runner.h) and what runs or reads the identification tests.
//
// Inputs: an IdentRequest - the tests in order and the scenario as the user knows it (its `ident`
//   group holds the tests' parameters, control/ident_sequence.h). Outputs, through an IdentSink, on
//   the worker thread that called acquire(): each test's start, its samples while it runs (live
//   plots; optional), and its RecordedRun when it is complete (what the fit reads, with the
//   scenario the drive ran). acquire() returns empty when every test is done, else the reason
//   (naming the test, the folder or the file); it returns soon after stop_requested().
// Sources here: SimulatorIdentSource (the embedded simulator; optionally on a "hidden machine" whose
//   plant, inverter and sensors differ from the scenario without the fit knowing, as
//   `smc-sim identify --run-tests --machine-set` does) and FolderIdentSource (DIR/<test>/ with
//   recording.csv or samples.csv and run.json: the layout of `smc-sim identify --run-tests` and of
//   `smc-link identify`). A target over the link is the third (ui/target_ident_source.h): it runs
//   acquire() by starting the tests over the link and waiting (on this worker thread, never the UI
//   thread) for their done or error callbacks; IdentDock::set_target_source() plugs it in.
#include <atomic>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "control/ident_sequence.h"
#include "identify/recorded_run.h"
#include "model/sample.h"
#include "model/scenario.h"

namespace smc::ui {

struct IdentRequest {
  std::vector<control::IdentTest> tests;
  model::Scenario scenario;  ///< as the user knows it; scenario.ident: the tests' parameters
};

/// Called by a source on the worker thread (thread-safe towards the UI: the runner hands it over).
class IdentSink {
 public:
  virtual ~IdentSink() = default;
  /// Test `index` of the request starts; it lasts about duration_s.
  virtual void test_started(std::size_t index, double duration_s) = 0;
  /// Samples of the running test, in order (t_s from the run's start).
  virtual void test_samples(std::size_t index, std::span<const model::Sample> samples) = 0;
  /// The test's complete recording.
  virtual void test_done(std::size_t index, identify::RecordedRun run) = 0;
  virtual bool stop_requested() const = 0;
  /// The same as a flag for model::run_scenario and friends.
  virtual const std::atomic<bool>* stop_flag() const = 0;
};

class IdentSource {
 public:
  virtual ~IdentSource() = default;
  /// Runs or reads every test of `request` in order; empty on success, else why not.
  virtual std::string acquire(const IdentRequest& request, IdentSink& sink) = 0;
  /// The folder the source writes its recordings to (empty: none), for the dock's messages.
  virtual std::string recordings_dir() const { return {}; }
};

/// The scenario of test `test` as the user knows it (identify::ident_test_scenario), or why it is
/// invalid ("test dc: ...").
std::variant<model::Scenario, std::string> told_test_scenario(const IdentRequest& request, std::size_t index);

/// The embedded simulator: each test's scenario run on `machine_sets` (group.key=value) applied to
/// the request's scenario; the recording carries the scenario as the user knows it.
class SimulatorIdentSource : public IdentSource {
 public:
  explicit SimulatorIdentSource(std::vector<std::string> machine_sets = {})
      : machine_sets_(std::move(machine_sets)) {}
  std::string acquire(const IdentRequest& request, IdentSink& sink) override;

 private:
  std::vector<std::string> machine_sets_;
};

/// A folder of recordings: DIR/<test>/recording.csv or samples.csv, with run.json. The scenario is
/// run.json's "scenario" when it has one (smc-sim's), else the request's (smc-link's run.json holds
/// none). Every requested test must be there.
class FolderIdentSource : public IdentSource {
 public:
  explicit FolderIdentSource(std::string dir) : dir_(std::move(dir)) {}
  std::string acquire(const IdentRequest& request, IdentSink& sink) override;

 private:
  std::string dir_;
};

}  // namespace smc::ui
