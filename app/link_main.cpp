// smc-link: the hardware link from the command line, for batch work against a target.
//
//   smc-link ports                               serial ports the system knows
//   smc-link info ENDPOINT                       handshake; firmware, tick rate, schema, channels, and
//                                                the target's execution profile (load, jitter, stack)
//   smc-link get ENDPOINT KEY...                 read parameters
//   smc-link set ENDPOINT KEY=VALUE...           write with read-back (all or nothing)
//   smc-link run ENDPOINT [SCENARIO] [--controller ..] [--set ..] --out DIR
//                                                upload the scenario's gains, run, record DIR/recording.csv
//   smc-link capture ENDPOINT [SCENARIO] --channel NAME --level X [--edge rising] --pre N --post M
//                [--mode single] --out DIR      the same run with the target's triggered capture armed:
//                                                DIR/capture.csv, every tick around the trigger, t = 0 at it
//   smc-link pil ENDPOINT [SCENARIO | --paper] [--duration S] [--out DIR]
//                                                processor-in-the-loop runs compared with the host simulation
//   smc-link identify ENDPOINT [SCENARIO] [--tests dc,ac,no_load,coast] [--set ident.K=V] --out DIR
//                                                the identification tests on the target, one recording
//                                                (DIR/<test>/recording.csv + run.json) each
//   smc-link upload-estimates ENDPOINT FIT/scenario.json
//                                                the drive's machine estimates (drive.est_*, from which the
//                                                target derives the current-loop gains and the slip gain),
//                                                each read back; all or nothing
// ENDPOINT: /dev/ttyACM0[@baud][+rtscts] or host:port. Link timeouts: --silence-timeout-ms, ...
// (LinkOptions). Exit codes: 0 done, 1 link/target failure, 2 usage, 3 a run ended with samples missing (or
// its end not confirmed by the target, or a capture with samples missing), 4 (capture) no capture: no
// trigger during the run; `run` writes DIR/run.json, the run's report, in every case but usage.
#include <CLI/CLI.hpp>
#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QTimer>
#include <cstdio>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "app/link_capture.h"
#include "app/link_pil.h"
#include "app/scenario_args.h"
#include "control/vector_control.h"
#include "hardware/ident_plan/ident_plan.h"
#include "hardware/ident_session.h"
#include "hardware/protocol/params.h"
#include "hardware/target_link.h"
#include "hardware/target_stats.h"
#include "hardware/transport.h"
#include "model/scenario_io.h"

using namespace smc;
using namespace smc::hardware;

namespace {

struct Args {
  std::string endpoint;
  std::vector<std::string> items;  // keys or key=value
  app::ScenarioArgs scenario;
  std::string out;
  int decimation = 1;
  bool drive = false;
  int connect_timeout_s = 10;
  std::string key_file;           ///< the link's pre-shared key (hardware/key_auth.h); empty: none
  LinkOptions link;               ///< the timeouts below; connect/handshake from connect_timeout_s
  int handshake_timeout_ms = -1;  ///< -1: connect_timeout_s
  bool reconnect = false;
  std::vector<std::string> tests{"dc", "ac", "no_load", "coast"};  ///< identify: which, in order
  bool capture = false;  ///< `capture`: the run with a triggered capture armed
  CaptureRequest trigger;
};

// Exit code of a run that ended but whose samples are not all accounted for.
constexpr int kExitIncomplete = 3;

// Runs `body` once the link is ready; every path ends the event loop with an exit code.
int with_link(const Args& a, std::function<void(TargetLink&, std::function<void(int)>)> body) {
  LinkEndpoint ep;
  QString err;
  if (!parse_endpoint(QString::fromStdString(a.endpoint), ep, err)) {
    std::fprintf(stderr, "smc-link: %s\n", qPrintable(err));
    return 2;
  }
  LinkOptions o = a.link;
  o.handshake_timeout_ms = a.handshake_timeout_ms > 0 ? a.handshake_timeout_ms : a.connect_timeout_s * 1000;
  o.connect_timeout_ms = a.connect_timeout_s * 1000;
  o.auto_reconnect = a.reconnect;
  o.key_file = QString::fromStdString(a.key_file);
  if (const QString bad = check_link_options(o); !bad.isEmpty()) {
    std::fprintf(stderr, "smc-link: %s\n", qPrintable(bad));
    return 2;
  }
  TargetLink link;
  int code = 1;
  bool started = false;
  bool finished = false;
  const auto done = [&](int c) {
    if (finished) return;
    finished = true;
    code = c;
    QTimer::singleShot(0, [] { QCoreApplication::exit(0); });
  };
  // --reconnect: until the first handshake, a failed or lost connection is tried again (the link's
  // backoff) for --connect-timeout in all; once the command is under way a loss ends it (exit 1),
  // and a run is never started again.
  if (a.reconnect)
    QTimer::singleShot(a.connect_timeout_s * 1000, &link, [&] {
      if (!started) {
        std::fprintf(stderr, "smc-link: no connection within %d s\n", a.connect_timeout_s);
        done(1);
      }
    });
  QObject::connect(&link, &TargetLink::state_changed, [&](LinkState s, const QString& why) {
    if (s == LinkState::ready && !started) {
      started = true;
      std::fprintf(stderr, "smc-link: connected to %s (%s)\n", qPrintable(ep.to_string()), qPrintable(why));
      body(link, done);
    } else if (s == LinkState::disconnected) {
      std::fprintf(stderr, "smc-link: disconnected: %s\n", qPrintable(why));
      if (!a.reconnect || started) done(1);
    }
  });
  link.connect_to(ep, o);
  QCoreApplication::exec();
  QObject::disconnect(&link, nullptr, nullptr, nullptr);
  link.disconnect_from();
  return code;
}

bool lookup(const std::string& key, protocol::ParamId& id) {
  if (protocol::find_param(key.c_str(), id)) return true;
  std::fprintf(stderr, "smc-link: no parameter '%s' (smc-sim params lists them)\n", key.c_str());
  return false;
}

// `info`: how long to wait for the first STATS (the link polls at once, then every 500 ms).
constexpr int kInfoStatsWaitMs = 1500;

// The execution profile, as `info` prints it: "not reported" for what the target cannot measure.
void print_stats(const protocol::TargetStats& s) {
  const StatsFigures f = derive_figures(s);
  const char* unit = cycle_unit(s.clock_Hz);
  const auto us = [](const std::optional<double>& v) {
    return v ? QString::number(*v, 'f', 3) : QStringLiteral("-");
  };
  const auto pct = [](const std::optional<double>& v) {
    return v ? QStringLiteral("%1 %").arg(*v, 0, 'f', 2) : QStringLiteral("not reported");
  };
  if (s.control_Hz != 0)
    std::printf("control   %u Hz (%s us a tick), %llu ticks\n", s.control_Hz,
                qPrintable(us(f.tick_budget_us)), static_cast<unsigned long long>(s.control_ticks));
  else
    std::printf("control   not reported\n");
  if (f.cost_mean_us || f.cost_max_us || f.cost_last_us)
    std::printf("cost      mean %u, max %u, last %u %s a tick (%s, %s, %s us; counter %u Hz)\n",
                s.cycles_mean, s.cycles_max, s.cycles_last, unit, qPrintable(us(f.cost_mean_us)),
                qPrintable(us(f.cost_max_us)), qPrintable(us(f.cost_last_us)), s.clock_Hz);
  else
    std::printf("cost      not reported\n");
  if (f.load_mean_pct || f.load_max_pct)
    std::printf("load      mean %s, max %s\n", qPrintable(pct(f.load_mean_pct)),
                qPrintable(pct(f.load_max_pct)));
  else
    std::printf("load      not reported\n");
  std::printf("overruns  %u\n", s.overruns);
  if (f.jitter_max_us)
    std::printf("jitter    max %u %s (%s us)\n", s.jitter_max_cycles, unit, qPrintable(us(f.jitter_max_us)));
  else
    std::printf("jitter    not reported\n");
  if (f.stack_use_pct)
    std::printf("stack     %u of %u bytes (%s)\n", s.stack_used_bytes, s.stack_size_bytes,
                qPrintable(pct(f.stack_use_pct)));
  else
    std::printf("stack     not reported\n");
  std::printf("dropped   %u telemetry frames\n", s.telemetry_dropped);
}

int cmd_info(const Args& a) {
  return with_link(a, [](TargetLink& l, auto done) {
    const auto& t = l.target();
    std::printf("firmware  %s\nprotocol  %u\ntick rate %u Hz\nschema    %08x\nchannels  %lld\n",
                qPrintable(t.firmware_id), t.protocol_version, t.tick_Hz, t.schema_hash,
                static_cast<long long>(l.channels().size()));
    for (const auto& c : l.channels())
      std::printf("  %-15s [%s] x %g\n", qPrintable(c.name), qPrintable(c.unit),
                  static_cast<double>(c.scale));
    // Then the execution profile once: the link asks for it right after the handshake.
    auto finished = std::make_shared<bool>(false);
    const auto finish = [finished, done](const QString& not_reported) {
      if (*finished) return;
      *finished = true;
      if (!not_reported.isEmpty()) std::printf("profile   not reported (%s)\n", qPrintable(not_reported));
      done(0);
    };
    QObject::connect(&l, &TargetLink::stats_received, [finished, finish](const protocol::TargetStats& s) {
      if (*finished) return;
      print_stats(s);
      finish({});
    });
    QObject::connect(&l, &TargetLink::stats_unavailable, finish);
    QTimer::singleShot(kInfoStatsWaitMs, &l, [finish] { finish(QStringLiteral("no answer to GET_STATS")); });
  });
}

int cmd_get(const Args& a) {
  QVector<protocol::ParamId> ids;
  for (const auto& k : a.items) {
    protocol::ParamId id;
    if (!lookup(k, id)) return 2;
    ids.push_back(id);
  }
  return with_link(a, [ids](TargetLink& l, auto done) {
    QObject::connect(&l, &TargetLink::params_read,
                     [done](const QVector<ParamAssignment>& v, const QString& err) {
                       for (const auto& p : v)
                         std::printf("%s = %.17g\n", protocol::param_spec(p.id)->key, p.value);
                       if (!err.isEmpty()) std::fprintf(stderr, "smc-link: %s\n", qPrintable(err));
                       done(err.isEmpty() ? 0 : 1);
                     });
    l.read_params(ids);
  });
}

void report_upload(const UploadResult& r) {
  std::fprintf(stderr, "smc-link: %s\n", qPrintable(r.message));
}

int cmd_set(const Args& a) {
  QVector<ParamAssignment> values;
  for (const auto& item : a.items) {
    const auto eq = item.find('=');
    protocol::ParamId id;
    if (eq == std::string::npos || !lookup(item.substr(0, eq), id)) {
      if (eq == std::string::npos) std::fprintf(stderr, "smc-link: '%s' is not KEY=VALUE\n", item.c_str());
      return 2;
    }
    bool ok = false;
    double v = QString::fromStdString(item.substr(eq + 1)).toDouble(&ok);
    // An enumeration row also takes its names ("hosm_form=eq12"); the wire carries the number.
    const control::ParamSpec* spec = protocol::param_spec(id);
    if (!ok && spec != nullptr) ok = control::parse_param_name(*spec, item.substr(eq + 1).c_str(), v);
    if (!ok) {
      std::fprintf(stderr, "smc-link: '%s' is not a number\n", item.substr(eq + 1).c_str());
      return 2;
    }
    values.push_back({id, v});
  }
  return with_link(a, [values](TargetLink& l, auto done) {
    QObject::connect(&l, &TargetLink::upload_finished, [done](const UploadResult& r) {
      report_upload(r);
      done(r.ok ? 0 : 1);
    });
    l.apply_params(values);
  });
}

// DIR/run.json: the run's report (format "smc-link run report", version 1), for scripts.
// `scenario`: the run's (its excitation and rates are what `smc-sim freqresp` reads next to the recording).
QString write_report(const QString& path, const RunSummary& r, const LinkCounters& c, int exit_code,
                     const std::string& scenario_json) {
  nlohmann::ordered_json o;
  o["format"] = "smc-link run report";
  o["version"] = 1;
  o["end"] = r.end.toStdString();
  o["complete"] = r.complete();
  o["end_confirmed"] = r.end_confirmed;
  o["exit_code"] = exit_code;
  o["samples_received"] = r.samples;
  if (r.end_confirmed) {
    o["samples_expected"] = r.samples_expected;
    o["samples_missing"] = r.samples_missing;
    o["frames_expected"] = r.frames_expected;
    o["last_tick"] = r.last_tick;
  }
  o["frames_lost"] = r.lost_frames;
  o["first_tick"] = r.first_tick;
  o["decimation"] = r.decimation;
  o["tick_Hz"] = r.tick_Hz;
  o["crc_errors"] = c.crc_errors;
  o["header_errors"] = c.length_errors;
  o["frame_timeouts"] = c.frame_timeouts;
  o["rtt_max_ms"] = c.rtt_max_ms;
  o["longest_silence_ms"] = c.rx_gap_max_ms;
  o["recording"] = r.recording_path.toStdString();
  if (!r.recording_error.isEmpty()) o["recording_error"] = r.recording_error.toStdString();
  o["scenario"] = nlohmann::ordered_json::parse(scenario_json);
  const QByteArray text = QByteArray::fromStdString(o.dump(4) + "\n");
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate) || f.write(text) != text.size())
    return QStringLiteral("cannot write %1: %2").arg(path, f.errorString());
  return {};
}

int cmd_run(const Args& a) {
  const auto s = app::resolve_scenario(a.scenario);
  if (!s) return 2;
  if (a.decimation < 1 || a.decimation > 65535) {
    std::fprintf(stderr, "smc-link: --decimation must be in 1..65535\n");
    return 2;
  }
  if (!QDir().mkpath(QString::fromStdString(a.out))) {
    std::fprintf(stderr, "smc-link: cannot create %s\n", a.out.c_str());
    return 1;
  }
  protocol::ParamSet set;
  set.gains = s->gains;
  set.drive = model::effective_drive(*s);  // the estimates the scenario's own drive uses
  set.excite = s->excite;                  // off unless the scenario excites (then freqresp reads it)
  const auto values = param_assignments(set, true, a.drive, false, true);
  RunRequest req;
  req.controller = s->controller;
  req.reference = s->reference;
  req.decimation = static_cast<std::uint16_t>(a.decimation);
  req.recording_path = QString::fromStdString(a.out) + QStringLiteral("/recording.csv");
  const QString out_dir = QString::fromStdString(a.out);
  const bool capture = a.capture;
  const CaptureRequest trigger = a.trigger;
  const std::string scenario_json = model::scenario_to_json(*s);
  return with_link(a, [values, req, out_dir, capture, trigger, scenario_json](TargetLink& l, auto done_link) {
    // With a capture: armed before the run starts, and the end waits for the captures still coming.
    auto cap = std::make_shared<app::CaptureRun>();
    if (capture)
      cap->connect(
          l, out_dir, trigger, [&l, req] { l.start_run(req); }, done_link);
    const auto done = [cap, capture, done_link](int code) {
      if (capture && cap->armed() && code != 1) return cap->run_ended(code);
      done_link(code);
    };
    QObject::connect(&l, &TargetLink::upload_finished,
                     [&l, req, done, capture, trigger](const UploadResult& r) {
                       report_upload(r);
                       if (!r.ok) return done(1);
                       if (capture)
                         l.arm_capture(trigger);  // the run starts once the target took it (CaptureRun)
                       else
                         l.start_run(req);
                     });
    QObject::connect(&l, &TargetLink::command_failed, [done](const QString& why) {
      std::fprintf(stderr, "smc-link: %s\n", qPrintable(why));
      done(1);
    });
    QObject::connect(&l, &TargetLink::run_started, [](std::uint64_t tick) {
      std::fprintf(stderr, "smc-link: run started at target tick %llu\n",
                   static_cast<unsigned long long>(tick));
    });
    QObject::connect(&l, &TargetLink::run_finished, [&l, done, out_dir, scenario_json](const RunSummary& r) {
      const auto& c = l.counters();
      const bool target_ok =
          r.end.startsWith(QLatin1String("completed")) || r.end.startsWith(QLatin1String("stopped"));
      const int code = !r.recording_error.isEmpty() || !target_ok ? 1 : r.complete() ? 0 : kExitIncomplete;
      const auto u = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
      if (r.complete())
        std::printf("end %s\n", qPrintable(r.end));
      else if (r.end_confirmed)
        std::printf("end incomplete: %s with %llu of %llu samples missing\n", qPrintable(r.end),
                    u(r.samples_missing), u(r.samples_expected));
      else
        std::printf("end incomplete: %s, missing samples unknown\n", qPrintable(r.end));
      if (r.end_confirmed)
        std::printf("samples %llu of %llu (%llu missing)\nlost frames %llu of %llu (gaps %llu)\n",
                    u(r.samples), u(r.samples_expected), u(r.samples_missing), u(r.lost_frames),
                    u(r.frames_expected), u(c.sequence_gaps));
      else
        std::printf("samples %llu (expected: unknown)\nlost frames %llu or more (gaps %llu)\n", u(r.samples),
                    u(r.lost_frames), u(c.sequence_gaps));
      std::printf(
          "CRC errors %llu, header errors %llu, resyncs %llu, frame timeouts %llu\n"
          "round trip %.1f ms (max %.1f), longest silence %.0f ms\nrecording %s\n",
          u(c.crc_errors), u(c.length_errors), u(c.resyncs), u(c.frame_timeouts), c.rtt_ms, c.rtt_max_ms,
          c.rx_gap_max_ms, qPrintable(r.recording_path));
      if (!r.recording_error.isEmpty()) std::fprintf(stderr, "smc-link: %s\n", qPrintable(r.recording_error));
      if (const QString err = write_report(out_dir + QStringLiteral("/run.json"), r, c, code, scenario_json);
          !err.isEmpty()) {
        std::fprintf(stderr, "smc-link: %s\n", qPrintable(err));
        return done(1);
      }
      done(code);
    });
    l.apply_params(values);
  });
}

// `identify`: the tests one after the other (hardware::IdentSession); exit 0 when every test is
// recorded complete, 3 when one ended with samples missing, 1 for a fault, a refusal or a lost link.
int cmd_identify(const Args& a) {
  const auto s = app::resolve_scenario(a.scenario);
  if (!s) return 2;
  auto made = hardware::make_ident_plan(*s, a.tests, a.out);
  if (const auto* e = std::get_if<std::string>(&made)) {
    std::fprintf(stderr, "smc-link: %s\n", e->c_str());
    return 2;
  }
  const IdentPlan plan = std::get<IdentPlan>(std::move(made));
  return with_link(a, [plan](TargetLink& l, auto done) {
    auto* session = new IdentSession(l, &l);  // deleted with the link
    QObject::connect(session, &IdentSession::test_started, [](int i, int n, const QString& name) {
      std::fprintf(stderr, "smc-link: test %s (%d of %d)\n", qPrintable(name), i + 1, n);
    });
    QObject::connect(session, &IdentSession::test_finished, [](int, const IdentTestResult& r) {
      std::printf("test %s: %s, %llu samples -> %s\n", qPrintable(r.name), qPrintable(r.summary.end),
                  static_cast<unsigned long long>(r.summary.samples), qPrintable(r.dir));
    });
    QObject::connect(session, &IdentSession::finished, [plan, done](const QVector<IdentTestResult>& r) {
      std::printf("recorded %lld tests in %s; fit them with: smc-sim identify %s --out FIT\n",
                  static_cast<long long>(r.size()), qPrintable(plan.out_dir), qPrintable(plan.out_dir));
      done(0);
    });
    QObject::connect(
        session, &IdentSession::failed, [done](const QString& why, const QVector<IdentTestResult>& r) {
          std::fprintf(stderr, "smc-link: identify stopped: %s\n", qPrintable(why));
          for (const auto& t : r)
            std::fprintf(stderr, "smc-link: kept %s (%s, %llu samples)\n", qPrintable(t.dir),
                         qPrintable(t.summary.end), static_cast<unsigned long long>(t.summary.samples));
          const bool only_missing = !r.isEmpty() && !r.back().summary.complete() &&
                                    (r.back().summary.end.startsWith(QLatin1String("completed")) ||
                                     r.back().summary.end.startsWith(QLatin1String("stopped"))) &&
                                    r.back().summary.recording_error.isEmpty();
          done(only_missing ? kExitIncomplete : 1);
        });
    session->start(plan);
  });
}

// `upload-estimates`: the scenario's drive estimates (as its drive resolves them: from the plant when
// sim.estimates_follow_plant, which smc-sim identify's scenario.json has) written with read-back;
// TargetLink::apply_params restores every value written when one is refused or reads back otherwise.
int cmd_upload_estimates(const Args& a) {
  const auto s = app::resolve_scenario(a.scenario);
  if (!s) return 2;
  const hardware::EstimateUpload upload = hardware::estimate_assignments(*s);
  const QVector<ParamAssignment> values = upload.values;
  const control::CurrentLoopGains g = upload.derived;
  return with_link(a, [values, g](TargetLink& l, auto done) {
    QObject::connect(&l, &TargetLink::upload_finished, [values, g, done](const UploadResult& r) {
      report_upload(r);
      if (!r.ok) return done(1);
      for (const auto& v : values) std::printf("%s = %.9g\n", protocol::param_spec(v.id)->key, v.value);
      std::printf(
          "current loop (derived on the target): Kp %.6g V/A, Ki %.6g V/(A s), slip gain Rr^/Lr^ %.6g 1/s\n",
          static_cast<double>(g.Kp_V_per_A), static_cast<double>(g.Ki_V_per_A_s),
          static_cast<double>(g.slip_gain_per_s));
      done(0);
    });
    l.apply_params(values);
  });
}

}  // namespace

int main(int argc, char** argv) {
  QCoreApplication qapp(argc, argv);
  CLI::App cli{"smc-link - the hardware link of SMC Workbench from the command line"};
  cli.require_subcommand(1);
  cli.footer(
      "Exit codes: 0 done; 1 link or target failure (also a run that faulted or lost the link); 2 usage;\n"
      "3 a run ended with samples missing or its end not confirmed by the target (run.json says how many).");
  Args a;
  auto* ports = cli.add_subcommand("ports", "List the serial ports the system knows");
  auto* info = cli.add_subcommand("info", "Connect and print the target's identity and telemetry channels");
  auto* get = cli.add_subcommand("get", "Read parameters by key");
  auto* set = cli.add_subcommand("set", "Write parameters (KEY=VALUE), each read back; all or nothing");
  auto* run =
      cli.add_subcommand("run", "Upload a scenario's gains, run it on the target, record the telemetry");
  auto* identify = cli.add_subcommand(
      "identify",
      "Run the identification tests on the target one after the other, each recorded at the loop rate to "
      "DIR/<test>/recording.csv with DIR/<test>/run.json (the scenario): smc-sim identify DIR fits them");
  auto* upload = cli.add_subcommand(
      "upload-estimates",
      "Write a scenario's drive estimates drive.est_* (e.g. smc-sim identify's FIT/scenario.json) with "
      "read-back, all or nothing; the target derives the current-loop gains and the slip gain from them");
  auto* capture = cli.add_subcommand(
      "capture",
      "Run a scenario as `run` does, with the target's triggered capture armed: every control tick "
      "around the trigger (not decimated) to DIR/capture.csv, t = 0 at the trigger");
  for (auto* c : {info, get, set, run, identify, upload, capture}) {
    c->add_option("endpoint", a.endpoint, "/dev/ttyACM0[@baud][+rtscts] or host:port")->required();
    c->add_option("--connect-timeout", a.connect_timeout_s,
                  "Seconds to wait for the connection and handshake")
        ->capture_default_str()
        ->check(CLI::Range(1, 600));
    c->add_option("--key-file,--key", a.key_file,
                  "Pre-shared key of a target started with --key-file (64-128 hex digits, mode 0600)");
    c->add_option("--handshake-timeout-ms", a.handshake_timeout_ms,
                  "Wait for the target's HELLO this long (default: --connect-timeout)")
        ->check(CLI::Range(100, 600000));
    c->add_option("--silence-timeout-ms", a.link.silence_timeout_ms,
                  "No byte from the target for this long: the link is lost (the host's patience; the "
                  "target's own watchdog stops the motor after 200 ms without heartbeats)")
        ->capture_default_str()
        ->check(CLI::Range(50, 600000));
    c->add_option("--heartbeat-ms", a.link.heartbeat_ms, "HEARTBEAT period")
        ->capture_default_str()
        ->check(CLI::Range(5, 10000));
    c->add_option("--request-timeout-ms", a.link.request_timeout_ms,
                  "An unanswered request is sent again after this long")
        ->capture_default_str()
        ->check(CLI::Range(10, 60000));
    c->add_option("--request-retries", a.link.request_retries, "Times a request is sent again")
        ->capture_default_str()
        ->check(CLI::Range(0, 100));
    c->add_option("--frame-timeout-ms", a.link.frame_timeout_ms,
                  "A received frame not complete this long after its header is dropped (resync)")
        ->capture_default_str()
        ->check(CLI::Range(1, 60000));
    c->add_option("--run-end-timeout-ms", a.link.run_end_timeout_ms,
                  "After a run's end STATUS, wait this long for its RUN_END (the sample accounting)")
        ->capture_default_str()
        ->check(CLI::Range(10, 60000));
    c->add_flag("--reconnect", a.reconnect,
                "Until the first handshake, retry a failed or lost connection for --connect-timeout; a "
                "loss after it still ends the command, and a run is never restarted");
  }
  get->add_option("keys", a.items, "Parameter keys (smc-sim params lists them)")->required();
  set->add_option("assignments", a.items, "KEY=VALUE ...")->required();
  app::add_scenario_options(run, a.scenario);
  run->add_option("--out", a.out, "Folder for recording.csv")->required();
  run->add_option("--decimation", a.decimation, "Control ticks per telemetry sample");
  run->add_flag("--drive", a.drive, "Also upload the drive parameters (only while idle)");
  app::add_scenario_options(identify, a.scenario);
  identify->add_option("--out", a.out, "Folder for one sub-folder per test")->required();
  identify->add_option("--tests", a.tests, "Which tests, comma-separated, in this order")
      ->delimiter(',')
      ->capture_default_str();
  upload->add_option("scenario", a.scenario.scenario, "Scenario JSON file (or 'paper')")->required();
  upload->add_option("--set", a.scenario.sets, "Override a parameter of the scenario (repeatable)");
  app::add_scenario_options(capture, a.scenario);
  capture
      ->add_option("--out", a.out,
                   "Folder for capture.csv (capture-N.csv in modes normal and auto), "
                   "recording.csv and run.json")
      ->required();
  capture->add_option("--decimation", a.decimation, "Control ticks per telemetry sample (not the capture's)");
  capture->add_flag("--drive", a.drive, "Also upload the drive parameters");
  std::string trigger_channel, edge = "rising", mode = "single";
  capture->add_option("--channel", trigger_channel, "The trigger channel (smc-link info lists them)")
      ->required();
  capture->add_option("--level", a.trigger.level, "Trigger level, in the channel's unit")->required();
  capture->add_option("--edge", edge, "rising, falling or either")
      ->capture_default_str()
      ->check(CLI::IsMember({"rising", "falling", "either"}));
  capture->add_option("--pre", a.trigger.pre_samples, "Samples before the trigger sample")
      ->capture_default_str()
      ->check(CLI::Range(0, 65534));
  capture->add_option("--post", a.trigger.post_samples, "Samples from the trigger sample on (>= 1)")
      ->capture_default_str()
      ->check(CLI::Range(1, 65535));
  capture
      ->add_option("--mode", mode,
                   "single (one capture), normal (re-armed after each), auto (normal, and forced after "
                   "--auto-ticks without a trigger)")
      ->capture_default_str()
      ->check(CLI::IsMember({"single", "normal", "auto"}));
  capture
      ->add_option("--auto-ticks", a.trigger.auto_ticks,
                   "Mode auto: ticks armed without a trigger before a capture is forced")
      ->check(CLI::Range(1u, 0xFFFFFFFFu));
  app::PilArgs pil_args;
  auto* pil = cli.add_subcommand(
      "pil",
      "Processor-in-the-loop: the host steps the plant, the target's drive computes each tick; "
      "prints the differences from the all-host simulation");
  pil->add_option("endpoint", pil_args.endpoint, "/dev/ttyACM0[@baud] or host:port")->required();
  app::add_scenario_options(pil, pil_args.scenario);
  pil->add_flag("--paper", pil_args.paper,
                "The paper run of hosm, sgn, slotine and ppi, one after the other");
  pil->add_option("--duration", pil_args.duration_s, "Seconds of each run (replaces sim.duration_s)")
      ->check(CLI::Range(1e-3, 3600.0));
  pil->add_option("--out", pil_args.out, "Folder for pil-CONTROLLER.csv (theta and i*_qse of both runs)");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = cli.exit(e);
    return code == 0 ? 0 : 2;  // --help: 0; any usage error: 2, as documented (CLI11's own codes vary)
  }
  if (*ports) {
    for (const auto& p : available_serial_ports()) std::printf("%s\n", qPrintable(p));
    return 0;
  }
  if (*info) return cmd_info(a);
  if (*get) return cmd_get(a);
  if (*set) return cmd_set(a);
  if (*pil) return app::run_pil(pil_args);
  if (*identify) return cmd_identify(a);
  if (*upload) return cmd_upload_estimates(a);
  if (*capture) {
    a.capture = true;
    a.trigger.channel = QString::fromStdString(trigger_channel);
    a.trigger.edge = edge == "falling"  ? protocol::CaptureEdge::falling
                     : edge == "either" ? protocol::CaptureEdge::either
                                        : protocol::CaptureEdge::rising;
    a.trigger.mode = mode == "normal" ? protocol::CaptureMode::normal
                     : mode == "auto" ? protocol::CaptureMode::automatic
                                      : protocol::CaptureMode::single;
    if (a.trigger.mode == protocol::CaptureMode::automatic && a.trigger.auto_ticks == 0)
      a.trigger.auto_ticks = 5000;  // a second at 5 kHz
  }
  return cmd_run(a);
}
