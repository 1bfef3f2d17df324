#pragma once
// The metrics (model::Metrics, the columns of model::kMetricFields) of every visible, finished run,
// one row per run; sortable by any column (numerically); Ctrl+C copies the selection (or the whole
// table) as tab-separated text with a header. Values and headers are in the display units
// (ui/display_units.h: rad or deg, rad/s or rpm).
#include <QTableWidget>
#include <optional>

#include "ui/display_units.h"

namespace smc::ui {

class RunListModel;

class MetricsTable : public QTableWidget {
  Q_OBJECT
 public:
  explicit MetricsTable(QWidget* parent = nullptr);
  void refresh(const RunListModel& runs);
  /// The headers and values in these units (then refresh() again).
  void set_display_units(const DisplayUnits& units);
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
};

}  // namespace smc::ui
