#include "ui/run.h"

#include <cstring>

#include "control/controller_params.h"
#include "ui/param_rows.h"

namespace smc::ui {

QString condition_label(const model::Scenario& s) {
  switch (static_cast<model::LoadCondition>(static_cast<int>(s.load.condition))) {
    case model::LoadCondition::nominal: return QStringLiteral("nominal");
    case model::LoadCondition::high_inertia: return QStringLiteral("high inertia");
    case model::LoadCondition::dc_load: return QStringLiteral("DC load %1 N m").arg(s.load.T0_N_m);
    case model::LoadCondition::user_profile: return QStringLiteral("profile");
  }
  return QStringLiteral("?");
}

QString key_gains_label(const model::Scenario& s) {
  QStringList parts;
  for (const auto& row : control::controller_gain_table())
    if (gain_applies(row.spec.key, s.controller) && std::strcmp(row.spec.key, "i_q_limit_A") != 0 &&
        std::strcmp(row.spec.key, "hosm_form") != 0 && std::strcmp(row.spec.key, "ppi_speed_ff") != 0)
      parts << QStringLiteral("%1=%2").arg(QString::fromUtf8(row.spec.symbol)).arg(s.gains.*row.field);
  return parts.join(' ');
}

model::Metrics metrics_of(const model::Scenario& s, const std::vector<model::Sample>& samples) {
  model::MetricsSink m(static_cast<double>(s.gains.slot_phi_rad_per_s));
  for (const auto& x : samples) m.on_sample(x);
  m.finish();
  return m.metrics();
}

}  // namespace smc::ui
