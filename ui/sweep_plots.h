#pragma once
// The Sweep dock's results figure (QCustomPlot), chosen by the spec's axes:
//   Monte Carlo (any random axis)  per controller, a box plot of the metric over the points that ran to
//                                  the end (QCPStatisticalBox: quartiles, whiskers at 1.5 IQR) with
//                                  every point as a dot beside it;
//   one grid axis                  the metric against the axis value, one line per controller (log x
//                                  for a log axis);
//   two grid axes                  a heat map (QCPColorMap with a QCPColorScale) of the metric over the
//                                  two axes for one controller; cells are grid indices, ticks the values;
//   more grid axes                 the metric against the point index, one series per controller.
// Inputs: show(spec, rows, metric, controller) - rows in point order (ui/sweep_runner.h), metric an
// index into model::kMetricFields, controller the heat map's (an index into spec.controllers).
// Outputs: pointClicked(k) when a click lands on (the nearest mark to) point k's dot or cell.
#include <QWidget>
#include <cstddef>
#include <vector>

#include "ui/sweep_runner.h"

class QCPMarginGroup;
class QCustomPlot;
class QMouseEvent;

namespace smc::ui {

class SweepPlots : public QWidget {
  Q_OBJECT
 public:
  enum class Mode { empty, line, heat_map, boxes, by_index };

  explicit SweepPlots(QWidget* parent = nullptr);

  void show(const model::SweepSpec& spec, const std::vector<SweepRunner::Row>& rows, std::size_t metric,
            std::size_t controller);
  void clear();

  Mode mode() const { return mode_; }
  QCustomPlot* plot() const { return plot_; }
  /// Where point k is drawn (widget pixels of plot()); (-1, -1) if it is not.
  QPointF pixel_of(std::size_t k) const;
  /// The plotted (x, y) of point k: the axis value (or grid index, controller slot, point index) and
  /// the metric; false if it is not drawn. Heat map: y is the second axis' index, value the metric.
  struct Mark {
    double x = 0, y = 0, value = 0;
    std::size_t k = 0;
  };
  const std::vector<Mark>& marks() const { return marks_; }

 signals:
  void pointClicked(std::size_t k);

 private:
  void on_press(QMouseEvent* e);

  QCustomPlot* plot_;
  QCPMarginGroup* margins_ = nullptr;  ///< the heat map's (aligns the map and its colour scale)
  Mode mode_ = Mode::empty;
  std::vector<Mark> marks_;
};

}  // namespace smc::ui
