// smc-link run and capture: upload a scenario's gains, run it on the target, record the telemetry.
#include <QDir>
#include <QFile>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "app/link_capture.h"
#include "app/link_cli.h"
#include "hardware/protocol/params.h"
#include "model/scenario_io.h"

namespace smc::app {

using namespace smc::hardware;

namespace {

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

}  // namespace

int link_run(const LinkArgs& a) {
  const auto s = resolve_scenario(a.scenario);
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
    auto cap = std::make_shared<CaptureRun>();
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

}  // namespace smc::app
