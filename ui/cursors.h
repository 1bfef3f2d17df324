#pragma once
// Measurement cursors A and B: for every visible run and trace, the sampled value at each cursor
// (the last sample at or before the cursor time, no interpolation) and the delta B - A; the time
// between the cursors and its inverse (a period and its frequency) under the two times.
#include <QString>
#include <QWidget>
#include <vector>

#include "model/sample.h"
#include "ui/display_units.h"
#include "ui/stacked_plot.h"

class QDoubleSpinBox;
class QLabel;
class QTableWidget;

namespace smc::ui {

class RunListModel;

/// Index of the last sample with t_s <= t (0 when t is before the first); samples sorted by time.
std::size_t sample_index_at(const std::vector<model::Sample>& samples, double t_s);

struct CursorRow {
  QString run, trace;
  double t_a, t_b;  ///< the times of the samples used
  double a, b, delta;
};
std::vector<CursorRow> cursor_rows(const RunListModel& runs, const std::vector<TraceDef>& traces, double t_a,
                                   double t_b);

/// The cursor dock: the two times (editable) and the table of values and deltas.
class CursorPanel : public QWidget {
  Q_OBJECT
 public:
  CursorPanel(const RunListModel& runs, std::vector<TraceDef> traces, QWidget* parent = nullptr);
  double t_a() const;
  double t_b() const;
  void set_cursor(int which, double t);
  /// The table's traces and values in these units (cursor_rows() stays SI).
  void set_display_units(const DisplayUnits& units);
  void refresh();
  QTableWidget* table() const { return table_; }
  QLabel* deltaLabel() const { return delta_; }  ///< "Δt = B - A = 0.325 s, 1/Δt = 3.077 Hz"

 signals:
  void cursorsChanged(double t_a, double t_b);

 protected:
  void resizeEvent(QResizeEvent* e) override;  ///< the columns fit the dock's width

 private:
  void fit_columns();
  const RunListModel& runs_;
  std::vector<TraceDef> traces_;
  QDoubleSpinBox* a_;
  QDoubleSpinBox* b_;
  QTableWidget* table_;
  QLabel* delta_;
  std::size_t sized_rows_ = 0;
  DisplayUnits units_;
};

}  // namespace smc::ui
