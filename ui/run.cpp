#include "ui/run.h"

#include <cstring>

#include <QStringList>

#include "control/controller_params.h"
#include "control/reference.h"
#include "model/runner.h"
#include "ui/param_rows.h"

namespace smc::ui {

QString condition_label(const model::Scenario& s) {
  switch (model::load_condition(s.load)) {
    case model::LoadCondition::nominal:
      return QStringLiteral("nominal");
    case model::LoadCondition::high_inertia:
      return QStringLiteral("high inertia");
    case model::LoadCondition::dc_load:
      return QStringLiteral("DC load %1 N m").arg(s.load.T0_N_m);
    case model::LoadCondition::user_profile:
      return QStringLiteral("profile");
  }
  return QStringLiteral("?");
}

QString key_gains_label(const model::Scenario& s) {
  QStringList parts;
  for (const auto& row : control::controller_gain_table())
    if (control::controller_uses_gain(s.controller, row.spec.key) && !row.spec.integer &&
        std::strcmp(row.spec.key, "i_q_limit_A") != 0)
      parts << QStringLiteral("%1=%2").arg(QString::fromUtf8(row.spec.symbol)).arg(s.gains.*row.field);
  return parts.join(' ');
}

namespace {

struct Difference {
  QString what, from, to;
};

std::vector<Difference> diff(const model::Scenario& s, const model::Scenario& ref) {
  std::vector<Difference> out;
  const auto num = [](double v) { return format_value(v); };
  if (s.controller != ref.controller)
    out.push_back({QStringLiteral("controller"), QString::fromUtf8(control::controller_name(ref.controller)),
                   QString::fromUtf8(control::controller_name(s.controller))});
  for (const auto& row : control::controller_gain_table())
    if (control::controller_uses_gain(s.controller, row.spec.key) &&
        s.gains.*row.field != ref.gains.*row.field)
      out.push_back({QString::fromUtf8(row.spec.symbol), num(ref.gains.*row.field), num(s.gains.*row.field)});
  if (condition_label(s) != condition_label(ref))
    out.push_back({QStringLiteral("load"), condition_label(ref), condition_label(s)});
  if (s.plant.friction_enabled != ref.plant.friction_enabled)
    out.push_back({QStringLiteral("friction"), ref.plant.friction_enabled != 0 ? "on" : "off",
                   s.plant.friction_enabled != 0 ? "on" : "off"});
  if (s.reference.ref_kind != ref.reference.ref_kind)
    out.push_back({QStringLiteral("reference"),
                   QString::fromUtf8(control::reference_kind_name(control::reference_kind(ref.reference))),
                   QString::fromUtf8(control::reference_kind_name(control::reference_kind(s.reference)))});
  if (s.sim.duration_s != ref.sim.duration_s)
    out.push_back({QStringLiteral("duration"), num(ref.sim.duration_s) + " s", num(s.sim.duration_s) + " s"});
  return out;
}

}  // namespace

QString differences(const model::Scenario& s, const model::Scenario& ref) {
  QStringList parts;
  for (const auto& d : diff(s, ref)) parts << QStringLiteral("%1 %2 \u2192 %3").arg(d.what, d.from, d.to);
  return parts.join(", ");
}

QString difference_values(const model::Scenario& s, const model::Scenario& ref) {
  QStringList parts;
  for (const auto& d : diff(s, ref))
    parts << (d.what == "controller" ? d.to : QStringLiteral("%1=%2").arg(d.what, d.to));
  return parts.join(' ');
}

model::Metrics metrics_of(const model::Scenario& s, const std::vector<model::Sample>& samples) {
  model::MetricsSink m = model::metrics_sink(s);
  for (const auto& x : samples) m.on_sample(x);
  m.finish();
  return m.metrics();
}

}  // namespace smc::ui
