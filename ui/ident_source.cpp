#include "ui/ident_source.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "identify/identify.h"
#include "model/runner.h"
#include "model/scenario_io.h"
#include "model/sinks.h"

namespace smc::ui {

namespace {

const char* test_name(control::IdentTest t) {
  return control::kIdentTestNames.names[static_cast<int>(t)];
}

// Keeps every sample and hands them to the sink in batches (a few per plot refresh).
class LiveSink : public model::SampleSink {
 public:
  LiveSink(IdentSink& sink, std::size_t index) : sink_(sink), index_(index) {}
  void on_sample(const model::Sample& s) override {
    samples.push_back(s);
    if (samples.size() - sent_ >= kBatch) flush();
  }
  void finish() override { flush(); }
  void flush() {
    if (samples.size() > sent_) sink_.test_samples(index_, std::span(samples).subspan(sent_));
    sent_ = samples.size();
  }
  std::vector<model::Sample> samples;

 private:
  static constexpr std::size_t kBatch = 250;
  IdentSink& sink_;
  std::size_t index_;
  std::size_t sent_ = 0;
};

}  // namespace

std::variant<model::Scenario, std::string> told_test_scenario(const IdentRequest& request,
                                                              std::size_t index) {
  const control::IdentTest test = request.tests.at(index);
  const model::Scenario s = identify::ident_test_scenario(request.scenario, test);
  if (const auto errors = model::validate_scenario(s); !errors.empty())
    return std::string("test ") + test_name(test) + ": " + errors.front();
  return s;
}

std::string SimulatorIdentSource::acquire(const IdentRequest& request, IdentSink& sink) {
  model::Scenario machine = request.scenario;
  for (const auto& kv : machine_sets_)
    if (auto e = model::apply_scenario_override(machine, kv)) return "hidden machine: " + *e;
  for (std::size_t k = 0; k < request.tests.size(); ++k) {
    const char* name = test_name(request.tests[k]);
    auto told = told_test_scenario(request, k);
    if (auto* e = std::get_if<std::string>(&told)) return *e;
    // As the user knows it (the recording's scenario) and as the machine makes it (the samples).
    const model::Scenario& s = std::get<model::Scenario>(told);
    const model::Scenario m = identify::on_machine(s, machine);
    if (const auto errors = model::validate_scenario(m); !errors.empty())
      return std::string("test ") + name + " on the hidden machine: " + errors.front();
    sink.test_started(k, s.sim.duration_s);
    LiveSink live(sink, k);
    const auto report = model::run_scenario(m, &live, sink.stop_flag());
    live.flush();
    if (sink.stop_requested()) return "cancelled";
    if (report.outcome.end != model::RunOutcome::End::completed)
      return std::string("test ") + name + " did not complete: " +
             (report.outcome.fault ? report.outcome.fault->message : std::string("stopped"));
    sink.test_done(k,
                   identify::recorded_run_from_samples(std::string(name) + " (simulator)", s, live.samples));
  }
  return {};
}

std::string FolderIdentSource::acquire(const IdentRequest& request, IdentSink& sink) {
  namespace fs = std::filesystem;
  static const std::string layout =
      "a folder of identification recordings holds one folder per test (dc, ac, no_load, coast), each "
      "with recording.csv or samples.csv and run.json";
  if (dir_.empty()) return "choose a folder: " + layout;
  const fs::path dir(dir_);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return "'" + dir_ + "' is not a folder: " + layout;
  for (std::size_t k = 0; k < request.tests.size(); ++k) {
    if (sink.stop_requested()) return "cancelled";
    const std::string name = test_name(request.tests[k]);
    const fs::path sub = dir / name;
    if (!fs::is_directory(sub, ec))
      return "'" + sub.string() + "' is missing: " + layout + " (untick the tests that were not run)";
    sink.test_started(k, 0.0);
    // smc-sim's run.json holds the scenario; smc-link's does not: the request's (the dock's) then.
    bool has_scenario = false;
    if (std::ifstream f(sub / "run.json"); f) {
      const auto doc = nlohmann::json::parse(f, nullptr, false);
      has_scenario = doc.is_object() && doc.contains("scenario");
    }
    std::optional<model::Scenario> told;
    if (!has_scenario) {
      auto t = told_test_scenario(request, k);
      if (auto* e = std::get_if<std::string>(&t)) return *e;
      told = std::get<model::Scenario>(std::move(t));
    }
    auto loaded = identify::load_recorded_run(sub.string(), told ? &*told : nullptr);
    if (auto* e = std::get_if<std::string>(&loaded)) return *e;
    auto& run = std::get<identify::RecordedRun>(loaded);
    if (const auto got = control::ident_test(run.scenario.ident); got != request.tests[k])
      return "'" + sub.string() + "': its scenario is " +
             (got == control::IdentTest::none ? std::string("a normal run (ident.test = none)")
                                              : std::string("the ") + test_name(got) + " test") +
             ", not the " + name + " test";
    sink.test_done(k, std::move(run));
  }
  return {};
}

}  // namespace smc::ui
