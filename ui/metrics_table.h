#pragma once
// The metrics (model::Metrics, the columns of model::kMetricFields) of every visible, finished run,
// one row per run; sortable by any column (numerically); Ctrl+C copies the selection (or the whole
// table) as tab-separated text with a header (full values, in the display units: ui/display_units.h, rad or deg, rad/s or rpm). Cells show 4 significant digits (the
// full value in the tooltip) under two-line headers (name, unit), so the main columns fit a
// 1366-pixel-wide window. "Difference from baseline" (the context menu, set_difference_mode)
// shows each run's values as the difference from its baseline (RunListModel::baseline_for) and in
// percent; the baseline's own row keeps its values.
#include <QTableWidget>
#include <optional>

#include "ui/display_units.h"

class QAction;

namespace smc::ui {

class RunListModel;

class MetricsTable : public QTableWidget {
  Q_OBJECT
 public:
  explicit MetricsTable(QWidget* parent = nullptr);
  void refresh(const RunListModel& runs);
  /// The headers and values in these units (then refresh() again).
  void set_display_units(const DisplayUnits& units);
  void set_difference_mode(bool on);
  bool difference_mode() const { return difference_; }
  QAction* differenceAction() const { return difference_action_; }
  QString to_tsv() const;
  void copy() const;
  /// The full-precision value (in display units) of metric column `field` (index into kMetricFields)
  /// for the run named `run`.
  std::optional<double> value(const QString& run, int field) const;

 protected:
  void keyPressEvent(QKeyEvent* e) override;

 private:
  void set_headers();
  DisplayUnits units_;
  const RunListModel* runs_ = nullptr;  ///< of the last refresh
  bool difference_ = false;
  QAction* difference_action_;
};

}  // namespace smc::ui
