#include "ui/sweep_plots.h"

#include <qcustomplot.h>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <limits>

namespace smc::ui {

namespace {

const QColor kControllerColours[] = {QColor(31, 119, 180),  QColor(214, 39, 40),  QColor(44, 160, 44),
                                     QColor(148, 103, 189), QColor(255, 127, 14), QColor(140, 86, 75),
                                     QColor(227, 119, 194), QColor(127, 127, 127)};

QColor controller_colour(std::size_t c) {
  return kControllerColours[c % std::size(kControllerColours)];
}

bool ran(const model::PointResult& r) {
  return r.status != model::PointStatus::invalid;
}

double metric_of(const SweepRunner::Row& r, std::size_t metric) {
  return r.result.report.metrics.*(model::kMetricFields[metric].field);
}

QString axis_label(const model::SweepAxis& a) {
  return QString::fromStdString(a.key.path());
}

QString metric_label(std::size_t metric) {
  const auto& f = model::kMetricFields[metric];
  return QString("%1 [%2]").arg(f.label, f.unit);
}

// Quantile q of sorted v (linear interpolation between order statistics).
double quantile(const std::vector<double>& v, double q) {
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (pos - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

}  // namespace

SweepPlots::SweepPlots(QWidget* parent) : QWidget(parent), plot_(new QCustomPlot(this)) {
  auto* l = new QVBoxLayout(this);
  l->setContentsMargins(0, 0, 0, 0);
  l->addWidget(plot_);
  plot_->setObjectName("sweepPlot");
  plot_->setMinimumHeight(220);
  connect(plot_, &QCustomPlot::mousePress, this, &SweepPlots::on_press);
}

void SweepPlots::clear() {
  plot_->clearPlottables();
  plot_->plotLayout()->clear();
  plot_->plotLayout()->addElement(0, 0, new QCPAxisRect(plot_));
  // clear() removed the default axis rect: the axes live in the new one.
  plot_->xAxis = plot_->axisRect()->axis(QCPAxis::atBottom);
  plot_->yAxis = plot_->axisRect()->axis(QCPAxis::atLeft);
  plot_->xAxis2 = plot_->axisRect()->axis(QCPAxis::atTop);
  plot_->yAxis2 = plot_->axisRect()->axis(QCPAxis::atRight);
  plot_->legend = nullptr;
  delete margins_;  // its elements went with the layout
  margins_ = nullptr;
  marks_.clear();
  mode_ = Mode::empty;
}

void SweepPlots::show(const model::SweepSpec& spec, const std::vector<SweepRunner::Row>& rows,
                      std::size_t metric, std::size_t controller) {
  clear();
  auto* x = plot_->xAxis;
  auto* y = plot_->yAxis;
  std::vector<std::size_t> grid;
  for (std::size_t a = 0; a < spec.axes.size(); ++a)
    if (spec.axes[a].is_grid()) grid.push_back(a);
  const std::size_t nc = spec.controllers.size();

  if (spec.has_random_axes()) {
    mode_ = Mode::boxes;
    auto ticker = QSharedPointer<QCPAxisTickerText>::create();
    auto* box = new QCPStatisticalBox(x, y);
    box->setName("boxes");
    for (std::size_t c = 0; c < nc; ++c) {
      ticker->addTick(static_cast<double>(c), control::controller_name(spec.controllers[c]));
      std::vector<double> v;
      auto* dots = new QCPGraph(x, y);
      dots->setLineStyle(QCPGraph::lsNone);
      dots->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, controller_colour(c), 3));
      for (const auto& r : rows) {
        if (r.point.controller != spec.controllers[c] || !ran(r.result)) continue;
        const double m = metric_of(r, metric);
        // Dots beside the box, spread by the draw (golden-ratio steps: deterministic, even).
        const double jitter = std::fmod(static_cast<double>(r.point.draw) * 0.6180339887, 1.0) * 0.25;
        const double px = static_cast<double>(c) + 0.3 + jitter;
        dots->addData(px, m);
        marks_.push_back({px, m, m, r.point.index});
        // Distribution over the points that ran to the end, as the robustness report takes it.
        if (r.result.status == model::PointStatus::tracked ||
            r.result.status == model::PointStatus::untracked)
          v.push_back(m);
      }
      if (v.empty()) continue;
      std::sort(v.begin(), v.end());
      const double q1 = quantile(v, 0.25), q2 = quantile(v, 0.5), q3 = quantile(v, 0.75);
      const double iqr = q3 - q1;
      const double lo = *std::lower_bound(v.begin(), v.end(), q1 - 1.5 * iqr);
      const double hi = *(std::upper_bound(v.begin(), v.end(), q3 + 1.5 * iqr) - 1);
      box->addData(static_cast<double>(c), lo, q1, q2, q3, hi);
    }
    box->setWidth(0.4);
    x->setTicker(ticker);
    x->setRange(-0.6, static_cast<double>(nc) - 0.2);
    x->setLabel(QString("controller (%1 draws each)").arg(spec.draws));
    y->setLabel(metric_label(metric));
    y->rescale();
    plot_->replot();
    return;
  }

  if (grid.size() == 2) {
    mode_ = Mode::heat_map;
    const auto& a0 = spec.axes[grid[0]];
    const auto& a1 = spec.axes[grid[1]];
    const int n0 = static_cast<int>(a0.values.size()), n1 = static_cast<int>(a1.values.size());
    auto* map = new QCPColorMap(x, y);
    map->setName("heat map");
    map->data()->setSize(n0, n1);
    map->data()->setRange(QCPRange(0, std::max(n0 - 1, 1)), QCPRange(0, std::max(n1 - 1, 1)));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int i = 0; i < n0; ++i)
      for (int j = 0; j < n1; ++j) map->data()->setCell(i, j, nan);
    const auto want = spec.controllers[std::min(controller, nc - 1)];
    for (const auto& r : rows) {
      if (r.point.controller != want || !ran(r.result)) continue;
      const int i = static_cast<int>(r.point.grid_index / a1.values.size());
      const int j = static_cast<int>(r.point.grid_index % a1.values.size());
      const double m = metric_of(r, metric);
      map->data()->setCell(i, j, m);
      marks_.push_back({static_cast<double>(i), static_cast<double>(j), m, r.point.index});
    }
    QCPColorGradient g(QCPColorGradient::gpJet);  // its top is red: white stays 'no row yet'
    g.setNanHandling(QCPColorGradient::nhTransparent);
    map->setGradient(g);
    map->setInterpolate(false);
    auto* scale = new QCPColorScale(plot_);
    plot_->plotLayout()->addElement(0, 1, scale);
    scale->setType(QCPAxis::atRight);
    scale->axis()->setLabel(metric_label(metric));
    map->setColorScale(scale);  // the map takes the scale's gradient: set it there
    scale->setGradient(g);
    map->rescaleDataRange(true);
    margins_ = new QCPMarginGroup(plot_);
    plot_->axisRect()->setMarginGroup(QCP::msBottom | QCP::msTop, margins_);
    scale->setMarginGroup(QCP::msBottom | QCP::msTop, margins_);
    auto ticks = [](const model::SweepAxis& a) {
      auto t = QSharedPointer<QCPAxisTickerText>::create();
      const std::size_t step = std::max<std::size_t>(1, a.values.size() / 8);
      for (std::size_t i = 0; i < a.values.size(); i += step)
        t->addTick(static_cast<double>(i), QString::number(a.values[i], 'g', 4));
      return t;
    };
    x->setTicker(ticks(a0));
    y->setTicker(ticks(a1));
    x->setLabel(axis_label(a0));
    y->setLabel(axis_label(a1) + QString("   (%1)").arg(control::controller_name(want)));
    x->setRange(-0.5, n0 - 0.5);
    y->setRange(-0.5, n1 - 0.5);
    plot_->replot();
    return;
  }

  // A line per controller: against the axis value (one grid axis) or the point index (more).
  mode_ = grid.size() == 1 ? Mode::line : Mode::by_index;
  plot_->legend = new QCPLegend;
  plot_->axisRect()->insetLayout()->addElement(plot_->legend, Qt::AlignTop | Qt::AlignRight);
  plot_->legend->setLayer("legend");
  plot_->legend->setVisible(nc > 1);
  for (std::size_t c = 0; c < nc; ++c) {
    auto* gph = plot_->addGraph(x, y);
    gph->setName(control::controller_name(spec.controllers[c]));
    gph->setPen(QPen(controller_colour(c), 1.5));
    gph->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssDisc, 5));
    for (const auto& r : rows) {
      if (r.point.controller != spec.controllers[c] || !ran(r.result)) continue;
      const double px = mode_ == Mode::line ? r.point.values[grid[0]] : static_cast<double>(r.point.index);
      const double m = metric_of(r, metric);
      gph->addData(px, m);
      marks_.push_back({px, m, m, r.point.index});
    }
  }
  if (mode_ == Mode::line) {
    const auto& a = spec.axes[grid[0]];
    x->setLabel(axis_label(a));
    if (a.kind == model::AxisKind::log) {
      x->setScaleType(QCPAxis::stLogarithmic);
      x->setTicker(QSharedPointer<QCPAxisTickerLog>::create());
    }
  } else {
    x->setLabel(QString("point index (%1 grid axes)").arg(grid.size()));
  }
  y->setLabel(metric_label(metric));
  plot_->rescaleAxes();
  // A margin so end points are not on the frame.
  x->scaleRange(1.05, x->range().center());
  y->scaleRange(1.1, y->range().center());
  plot_->replot();
}

QPointF SweepPlots::pixel_of(std::size_t k) const {
  for (const auto& m : marks_)
    if (m.k == k) return {plot_->xAxis->coordToPixel(m.x), plot_->yAxis->coordToPixel(m.y)};
  return {-1, -1};
}

void SweepPlots::on_press(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton || marks_.empty()) return;
  const QPointF p = e->position();
  double best = std::numeric_limits<double>::infinity();
  std::size_t k = 0;
  for (const auto& m : marks_) {
    const double dx = plot_->xAxis->coordToPixel(m.x) - p.x(), dy = plot_->yAxis->coordToPixel(m.y) - p.y();
    if (const double d = dx * dx + dy * dy; d < best) best = d, k = m.k;
  }
  // A heat map cell is its whole area; a dot takes a click within 10 px.
  if (mode_ == Mode::heat_map) {
    const double cell_w = std::abs(plot_->xAxis->coordToPixel(1) - plot_->xAxis->coordToPixel(0));
    const double cell_h = std::abs(plot_->yAxis->coordToPixel(1) - plot_->yAxis->coordToPixel(0));
    if (best > 0.25 * (cell_w * cell_w + cell_h * cell_h)) return;
  } else if (best > 100.0) {
    return;
  }
  emit pointClicked(k);
}

}  // namespace smc::ui
