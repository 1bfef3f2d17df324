#pragma once
// The metrics (model::Metrics, the columns of model::kMetricFields) of every visible, finished run,
// one row per run; sortable by any column (numerically); Ctrl+C copies the selection (or the whole
// table) as tab-separated text with a header.
#include <QTableWidget>
#include <optional>

namespace smc::ui {

class RunListModel;

class MetricsTable : public QTableWidget {
  Q_OBJECT
 public:
  explicit MetricsTable(QWidget* parent = nullptr);
  void refresh(const RunListModel& runs);
  QString to_tsv() const;
  void copy() const;
  /// The raw value of metric column `field` (index into kMetricFields) for the run named `run`.
  std::optional<double> value(const QString& run, int field) const;

 protected:
  void keyPressEvent(QKeyEvent* e) override;
};

}  // namespace smc::ui
