#include "ui/target_ident_source.h"

#include <QPointer>
#include <chrono>
#include <condition_variable>
#include <optional>

#include "hardware/ident_plan/ident_plan.h"
#include "hardware/ident_session.h"
#include "hardware/link_thread.h"
#include "model/runner.h"
#include "ui/telemetry_samples.h"

namespace smc::ui {

bool TargetLinkHandle::call(std::function<void(hardware::TargetLink&)> fn) {
  const std::lock_guard lock(mutex_);
  if (!link_) return false;
  link_->call(std::move(fn));  // queued: returns at once
  return true;
}

bool TargetLinkHandle::post_ui(std::function<void()> fn) {
  const std::lock_guard lock(mutex_);
  if (!ui_ || !fn) return false;
  QMetaObject::invokeMethod(ui_, std::move(fn), Qt::QueuedConnection);
  return true;
}

void TargetLinkHandle::close() {
  const std::lock_guard lock(mutex_);
  link_ = nullptr;
  ui_ = nullptr;
}

namespace {

constexpr auto kWake = std::chrono::milliseconds(50);  // the worker hands samples on at this rate
constexpr auto kStopGrace = std::chrono::seconds(5);   // after a cancel, wait this long for the target
const char* test_name(control::IdentTest t) {
  return control::kIdentTestNames.names[static_cast<int>(t)];
}

}  // namespace

// Between the link's thread (the session's signals, the telemetry) and the worker (acquire()).
struct TargetIdentSource::Shared {
  struct Event {
    enum Kind { started, finished } kind;
    int index;
    QString dir;  ///< finished: DIR/<test>
  };
  std::mutex mutex;
  std::condition_variable wake;
  std::vector<Event> events;           // guarded by mutex
  std::vector<model::Sample> samples;  // guarded by mutex: of test `samples_index`
  int samples_index = -1;              // guarded by mutex
  std::optional<std::string> end;      // guarded by mutex: set once; empty string: all recorded

  // The link's thread only.
  QPointer<hardware::IdentSession> session;
  ChannelMapping mapping;
  double tick_Hz = 0;
  std::vector<double> t0_s;  ///< per test: when its scenario's run starts (the pre-roll)
  int next_test = -1;        ///< the test whose parameters are being written
  int running_test = -1;     ///< the test whose run is under way (its telemetry is forwarded)
  std::uint64_t tick0 = 0;

  void push(Event e) {
    {
      const std::lock_guard lock(mutex);
      events.push_back(std::move(e));
    }
    wake.notify_one();
  }
  void finish(std::string why) {
    {
      const std::lock_guard lock(mutex);
      if (!end) end = std::move(why);
    }
    wake.notify_one();
  }
};

TargetIdentSource::TargetIdentSource(std::shared_ptr<TargetLinkHandle> link, std::string out_dir,
                                     std::function<void()> on_end)
    : link_(std::move(link)), out_dir_(std::move(out_dir)), on_end_(std::move(on_end)) {}

TargetIdentSource::~TargetIdentSource() {
  link_->post_ui(std::move(on_end_));  // the acquisition is over (or never started)
}

std::string TargetIdentSource::acquire(const IdentRequest& request, IdentSink& sink) {
  std::string why = run(request, sink);
  if (why.empty() || why == "cancelled") return why;
  return "target: " + why + " (recordings in " + out_dir_ + ")";
}

std::string TargetIdentSource::run(const IdentRequest& request, IdentSink& sink) {
  std::vector<std::string> names;
  std::vector<model::Scenario> told;
  for (std::size_t k = 0; k < request.tests.size(); ++k) {
    names.emplace_back(test_name(request.tests[k]));
    auto s = told_test_scenario(request, k);
    if (auto* e = std::get_if<std::string>(&s)) return *e;
    told.push_back(std::get<model::Scenario>(std::move(s)));
  }
  auto made = hardware::make_ident_plan(request.scenario, names, out_dir_);
  if (auto* e = std::get_if<std::string>(&made)) return *e;
  const hardware::IdentPlan plan = std::get<hardware::IdentPlan>(std::move(made));

  auto shared = std::make_shared<Shared>();
  std::vector<double> t0_s;
  for (const auto& s : told) t0_s.push_back(model::start_time_s(s));
  const bool posted = link_->call([shared, plan, t0_s](hardware::TargetLink& link) {
    Shared& sh = *shared;
    sh.t0_s = t0_s;
    // A child of the link: should the link's thread end first (the panel closed), it goes with it.
    auto* session = new hardware::IdentSession(link, &link);
    sh.session = session;
    sh.mapping = map_channels(link.channels());
    sh.tick_Hz = static_cast<double>(link.target().tick_Hz);
    QObject::connect(session, &hardware::IdentSession::test_started, session,
                     [shared](int index, int, const QString&) {
                       shared->next_test = index;  // its parameters first; the run starts later
                       shared->running_test = -1;
                       shared->push({Shared::Event::started, index, {}});
                     });
    QObject::connect(&link, &hardware::TargetLink::run_started, session, [shared](std::uint64_t tick) {
      shared->tick0 = tick;
      shared->running_test = shared->next_test;
    });
    QObject::connect(&link, &hardware::TargetLink::telemetry_received, session,
                     [shared](const hardware::TelemetryBlock& block) {
                       Shared& s = *shared;
                       if (s.running_test < 0 || s.running_test >= static_cast<int>(s.t0_s.size())) return;
                       std::vector<model::Sample> batch;
                       append_samples(s.mapping, block, s.tick0, s.tick_Hz, s.t0_s[s.running_test], batch);
                       const std::lock_guard lock(s.mutex);
                       if (s.samples_index != s.running_test) s.samples.clear();
                       s.samples_index = s.running_test;
                       s.samples.insert(s.samples.end(), batch.begin(), batch.end());
                     });
    QObject::connect(&link, &hardware::TargetLink::run_finished, session,
                     [shared](const hardware::RunSummary&) { shared->running_test = -1; });
    QObject::connect(session, &hardware::IdentSession::test_finished, session,
                     [shared](int index, const hardware::IdentTestResult& r) {
                       shared->push({Shared::Event::finished, index, r.dir});
                     });
    QObject::connect(session, &hardware::IdentSession::finished, session,
                     [shared, session](const QVector<hardware::IdentTestResult>&) {
                       shared->finish({});
                       session->deleteLater();
                     });
    QObject::connect(
        session, &hardware::IdentSession::failed, session,
        [shared, session](const QString& why, const QVector<hardware::IdentTestResult>&) {
          shared->finish(why.isEmpty() ? std::string("the identification stopped") : why.toStdString());
          session->deleteLater();
        });
    QObject::connect(session, &QObject::destroyed, [shared] {
      shared->finish("the link was closed (the Target panel went away)");  // a no-op after finish()
    });
    session->start(plan);
  });
  if (!posted) return "the target is no longer connected (the Target panel was closed)";

  // The session's reports, handed to the sink here on the worker thread.
  bool cancel_sent = false;
  std::chrono::steady_clock::time_point give_up{};
  std::size_t sent = 0;  // samples of the current test handed to the sink
  int current = -1;
  for (;;) {
    std::vector<Shared::Event> events;
    std::vector<model::Sample> fresh;
    std::optional<std::string> end;
    {
      std::unique_lock lock(shared->mutex);
      shared->wake.wait_for(lock, kWake, [&] { return !shared->events.empty() || shared->end.has_value(); });
      events.swap(shared->events);
      if (shared->samples_index == current && shared->samples.size() > sent) {
        fresh.assign(shared->samples.begin() + static_cast<long>(sent), shared->samples.end());
        sent = shared->samples.size();
      }
      end = shared->end;
    }
    if (!fresh.empty()) sink.test_samples(static_cast<std::size_t>(current), fresh);
    for (const auto& e : events) {
      const auto k = static_cast<std::size_t>(e.index);
      if (k >= told.size()) continue;
      if (e.kind == Shared::Event::started) {
        current = e.index;
        sent = 0;
        sink.test_started(k, told[k].sim.duration_s);  // as the samples' t_s count
        continue;
      }
      // The recording as the folder source reads it: with the scenario the session wrote beside it.
      auto loaded = identify::load_recorded_run(e.dir.toStdString(), nullptr);
      if (auto* why = std::get_if<std::string>(&loaded)) {
        link_->call([shared](hardware::TargetLink&) {
          if (shared->session) shared->session->cancel();
        });
        return "test " + names[k] + ": " + *why;
      }
      auto& run = std::get<identify::RecordedRun>(loaded);
      run.name = names[k] + " (target)";
      sink.test_done(k, std::move(run));
    }
    if (end) {
      if (sink.stop_requested()) return "cancelled";
      return *end;
    }
    if (sink.stop_requested() && !cancel_sent) {
      cancel_sent = true;
      give_up = std::chrono::steady_clock::now() + kStopGrace;
      if (!link_->call([shared](hardware::TargetLink&) {
            if (shared->session) shared->session->cancel();
          }))
        return "cancelled";
    }
    if (cancel_sent && std::chrono::steady_clock::now() > give_up)
      return "cancelled (the target did not confirm the stop)";
  }
}

}  // namespace smc::ui
