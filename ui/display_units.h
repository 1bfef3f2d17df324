#pragma once
// Display units: angles in rad or deg, speeds in rad/s or rpm - a choice of the view (View menu), never
// of the data. Every value is stored in SI (rad, rad/s, as model::Sample and the metrics); what is shown
// - the plots' axes, the cursor table, the metrics table, the spectrum - and the CSV export's header and
// values go through one DisplayUnits:
//   degrees: rad -> deg (x 180/pi)
//   rpm:     rad/s -> rpm (x 60/(2 pi)); rad/s^2 -> rpm/s (the phase portrait's ds/dt)
// Other units are shown as they are. A unit is recognised where it stands alone: in a label it is the
// text inside the last "[...]" ("position error [rad]").
#include <QString>
#include <QStringView>

class QCPAxis;

namespace smc::ui {

struct DisplayUnits {
  bool degrees = false;
  bool rpm = false;

  /// The unit a quantity stored in `si_unit` is shown in.
  QString unit(QStringView si_unit) const;
  /// The factor: shown value = factor x stored value (1 when the unit is shown as it is).
  double factor(QStringView si_unit) const;
  /// `label` with the unit in its last "[...]" replaced by the shown one.
  QString label(const QString& label) const;
  /// The factor of the unit in `label`'s last "[...]" (1 if none).
  double label_factor(const QString& label) const;
  friend bool operator==(const DisplayUnits&, const DisplayUnits&) = default;
};

/// The unit inside the last "[...]" of `label`; empty if none.
QStringView label_unit(const QString& label);

/// Shows `axis` in display units: its tick labels are the stored values x `factor` at round shown
/// values (the data stays in SI), its label `label`. factor 1 restores the plain ticker.
void set_axis_display(QCPAxis* axis, const QString& label, double factor);

}  // namespace smc::ui
