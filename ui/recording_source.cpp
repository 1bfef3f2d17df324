#include "ui/recording_source.h"

#include <QFileInfo>
#include <charconv>
#include <cmath>

#include "ui/telemetry_samples.h"

namespace smc::ui {
namespace {

// The recorder writes a channel of scale 1 as the shortest text of its float, which reads back as
// the nearest double, not the float the link delivered; a scaled channel as the shortest text of
// its double (exact). A value whose text is its float's shortest text is taken as that float, so
// the samples equal the live run's bit for bit.
double as_recorded(double x) {
  if (!std::isfinite(x)) return x;
  const float f = static_cast<float>(x);
  if (static_cast<double>(f) == x) return x;
  char buf[32];
  const auto w = std::to_chars(buf, buf + sizeof buf, f);
  double back = 0.0;
  const auto r = std::from_chars(buf, w.ptr, back);
  return r.ec == std::errc{} && back == x ? static_cast<double>(f) : x;
}

}  // namespace

std::variant<RecordedRun, QString> recorded_run(const hardware::Recording& rec, double t0_s) {
  if (rec.tick_Hz == 0) return QStringLiteral("the recording gives no tick rate");
  QVector<hardware::ChannelInfo> infos;
  for (const auto& c : rec.channels) infos.push_back({c.name, c.unit, 1.0f});
  const ChannelMapping mapping = map_channels(infos);
  if (mapping.mapped() == 0)
    return QStringLiteral("no column is a sample field (theta_err, i_qse, ...): %1")
        .arg(mapping.ignored.join("; "));
  RecordedRun out;
  out.ignored = mapping.ignored;
  for (std::size_t c = 0; c < rec.channels.size(); ++c)
    if (mapping.channels[c].field) out.channels.push_back({rec.channels[c].name, rec.channels[c].unit});
  const std::size_t rows = rec.ticks.size();
  const std::uint64_t tick0 = rec.first_tick ? *rec.first_tick : (rows ? rec.ticks.front() : 0);
  const double tick_Hz = static_cast<double>(rec.tick_Hz);
  std::vector<double> values(rec.channels.size());
  out.samples.reserve(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    for (std::size_t c = 0; c < values.size(); ++c) values[c] = as_recorded(rec.columns[c][i]);
    // As append_samples(): signed ticks from the run's first, over the tick rate, from t0_s.
    const auto dtick = static_cast<std::int64_t>(rec.ticks[i] - tick0);
    out.samples.push_back(sample_of(mapping, values.data(), t0_s + static_cast<double>(dtick) / tick_Hz));
  }
  if (rec.end && rec.end->end == QLatin1String("completed")) {
    out.end.end = model::RunOutcome::End::completed;
  } else {
    out.end.end = model::RunOutcome::End::stopped;  // kept, with what ended it, as a live run
    out.end.reason = rec.end           ? rec.end->end
                     : rec.format == 1 ? QStringLiteral("end not recorded (format 1)")
                                       : QStringLiteral("cut short (no end line)");
  }
  return out;
}

QString RecordingSource::open(const QString& path, const model::Scenario& scenario) {
  hardware::Recording rec;
  QString error;
  if (!hardware::read_recording(path, rec, error)) return error;
  auto r = recorded_run(rec, model::start_time_s(scenario));
  if (auto* e = std::get_if<QString>(&r)) return QStringLiteral("%1: %2").arg(path, *e);
  RecordedRun& run = std::get<RecordedRun>(r);
  ignored_ = run.ignored;
  RunStart start;
  start.run.scenario = scenario;
  start.run.hardware = true;  // a target's telemetry, not a simulation: no regeneration from the scenario
  start.run.name = QStringLiteral("REC %1").arg(QFileInfo(path).completeBaseName());
  start.channels = std::move(run.channels);
  emit runBegun(start);
  emit samplesArrived(run.samples);
  emit runEnded(run.end);
  return {};
}

}  // namespace smc::ui
