#include "ui/telemetry_samples.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace smc::ui {
namespace {

const model::SampleColumn* column_named(const QString& name) {
  for (const auto& c : model::kSampleColumns)
    if (name == QLatin1String(c.name)) return &c;
  return nullptr;
}

// Units a target may reasonably send instead of the column's SI unit (e.g. an encoder in degrees).
struct UnitConversion {
  const char* from;
  const char* to;
  double factor;
};
constexpr UnitConversion kConversions[] = {
    {"deg", "rad", std::numbers::pi / 180.0},
    {"deg/s", "rad/s", std::numbers::pi / 180.0},
    {"rpm", "rad/s", 2.0 * std::numbers::pi / 60.0},
    {"mA", "A", 1e-3},
};

}  // namespace

int ChannelMapping::mapped() const {
  int n = 0;
  for (const auto& e : channels) n += e.field != nullptr;
  return n;
}

ChannelMapping map_channels(const QVector<hardware::ChannelInfo>& channels) {
  ChannelMapping m;
  m.channels.resize(static_cast<std::size_t>(channels.size()));
  std::vector<double model::Sample::*> seen;
  for (qsizetype k = 0; k < channels.size(); ++k) {
    const auto& ch = channels[k];
    const QString what = QStringLiteral("%1 [%2]").arg(ch.name, ch.unit);
    const model::SampleColumn* col = column_named(ch.name);
    if (!col || col->field == &model::Sample::t_s) {  // time comes from the tick, never a channel
      m.ignored << QStringLiteral("%1: not a sample field").arg(what);
      continue;
    }
    double factor = 0.0;
    if (ch.unit.isEmpty() || ch.unit == QLatin1String(col->unit)) factor = 1.0;
    for (const auto& c : kConversions)
      if (ch.unit == QLatin1String(c.from) && QLatin1String(c.to) == QLatin1String(col->unit))
        factor = c.factor;
    if (factor == 0.0) {
      m.ignored << QStringLiteral("%1: unit is not %2").arg(what, QLatin1String(col->unit));
      continue;
    }
    if (std::find(seen.begin(), seen.end(), col->field) != seen.end()) {
      m.ignored << QStringLiteral("%1: duplicate").arg(what);
      continue;
    }
    seen.push_back(col->field);
    m.channels[static_cast<std::size_t>(k)] = {col->field, factor};
  }
  const auto has = [&](double model::Sample::*f) {
    return std::find(seen.begin(), seen.end(), f) != seen.end();
  };
  using S = model::Sample;
  m.derive_theta_err = !has(&S::theta_err_rad) && has(&S::theta_rad) && has(&S::theta_ref_rad);
  m.derive_omega_err =
      !has(&S::omega_err_rad_per_s) && has(&S::omega_rad_per_s) && has(&S::omega_ref_rad_per_s);
  return m;
}

model::Sample sample_of(const ChannelMapping& mapping, const double* values, double t_s) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  model::Sample s;
  for (const auto& c : model::kSampleColumns) s.*c.field = nan;
  s.flags = 0;
  s.t_s = t_s;
  for (std::size_t c = 0; c < mapping.channels.size(); ++c) {
    const auto& e = mapping.channels[c];
    if (e.field) s.*e.field = values[c] * e.factor;
  }
  if (mapping.derive_theta_err) s.theta_err_rad = s.theta_rad - s.theta_ref_rad;
  if (mapping.derive_omega_err) s.omega_err_rad_per_s = s.omega_rad_per_s - s.omega_ref_rad_per_s;
  return s;
}

bool append_samples(const ChannelMapping& mapping, const hardware::TelemetryBlock& block,
                    std::uint64_t run_tick0, double tick_Hz, double t0_s, std::vector<model::Sample>& out) {
  if (block.channel_count != static_cast<int>(mapping.channels.size()) || !(tick_Hz > 0.0) ||
      block.values.size() < static_cast<qsizetype>(block.sample_count) * block.channel_count)
    return false;
  out.reserve(out.size() + static_cast<std::size_t>(block.sample_count));
  for (int i = 0; i < block.sample_count; ++i) {
    const std::uint64_t tick = block.first_tick + static_cast<std::uint64_t>(i) * block.decimation;
    // Signed: a sample before the run's first tick (not expected) still gets a meaningful time.
    const auto dtick = static_cast<std::int64_t>(tick - run_tick0);
    const double* row = block.values.constData() + static_cast<qsizetype>(i) * block.channel_count;
    out.push_back(sample_of(mapping, row, t0_s + static_cast<double>(dtick) / tick_Hz));
  }
  return true;
}

}  // namespace smc::ui
