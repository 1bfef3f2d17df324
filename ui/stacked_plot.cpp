#include "ui/stacked_plot.h"

#include <QActionGroup>
#include <QApplication>
#include <QClipboard>
#include <QTimer>
#include <algorithm>
#include <cmath>
#include <limits>

namespace smc::ui {

StackedPlot::StackedPlot(std::vector<PanelDef> panels, QWidget* parent)
    : QCustomPlot(parent), panels_(std::move(panels)) {
  setAutoAddPlottableToLegend(false);  // the legends list what add_run() and the keys put there
  // Buffers: [background grid main axes] [live] [legend] [overlay]. A replot of the live runs
  // redraws the live and legend buffers and composes the others as they are.
  addLayer("live", layer("axes"), limAbove);
  live_layer_ = layer("live");
  live_layer_->setMode(QCPLayer::lmBuffered);
  layer("legend")->setMode(QCPLayer::lmBuffered);
  connect(this, &QCustomPlot::afterReplot, this, [this] {
    if (partial_) return;
    ++full_replots_;
    full_pending_ = live_dirty_ = false;
    drawn_view_ = view();
    drawn_size_ = size();
  });
  setInteractions(QCP::iRangeDrag | QCP::iRangeZoom | QCP::iSelectAxes);
  setNoAntialiasingOnDrag(true);
  auto* margins = new QCPMarginGroup(this);
  for (std::size_t k = 0; k < panels_.size(); ++k) {
    QCPAxisRect* r = k == 0 ? axisRect() : new QCPAxisRect(this);
    if (k > 0) plotLayout()->addElement(static_cast<int>(k), 0, r);
    r->setMarginGroup(QCP::msLeft | QCP::msRight, margins);
    r->axis(QCPAxis::atLeft)->setLabel(panels_[k].y_label);
    r->axis(QCPAxis::atLeft)->setLabelFont(QFont(font().family(), 7));  // fits a ~90 px panel
    r->axis(QCPAxis::atBottom)->setLabel(k + 1 == panels_.size() ? tr("t [s]") : QString());
    // One time axis: its numbers under the lowest panel only, so the panels get their height.
    r->axis(QCPAxis::atBottom)->setTickLabels(k + 1 == panels_.size());
    r->setAutoMargins(QCP::msLeft | QCP::msRight | QCP::msBottom);  // no top axis: a thin gap
    r->setMargins(QMargins(0, 6, 0, 0));
    r->setRangeDrag(Qt::Horizontal | Qt::Vertical);
    r->setRangeZoom(Qt::Horizontal | Qt::Vertical);
    for (auto* ax : r->axes()) ax->setSelectableParts(QCPAxis::spAxis | QCPAxis::spTickLabels);
    connect(r->axis(QCPAxis::atBottom), qOverload<const QCPRange&>(&QCPAxis::rangeChanged), this,
            [this](const QCPRange& range) {
              if (syncing_) return;
              syncing_ = true;  // one shared time axis: every panel follows the one moved
              for (auto* o : rects_) o->axis(QCPAxis::atBottom)->setRange(range);
              syncing_ = false;
              emit xRangeChanged(range);
            });
    auto* a = new QCPItemStraightLine(this);
    auto* b = new QCPItemStraightLine(this);
    for (auto* line : {a, b}) {
      line->setClipAxisRect(r);
      for (auto* p : {line->point1, line->point2})
        p->setAxes(r->axis(QCPAxis::atBottom), r->axis(QCPAxis::atLeft));
      line->setVisible(false);
      line->setSelectable(false);
    }
    a->setPen(QPen(QColor(0, 90, 200), 1, Qt::DashLine));
    b->setPen(QPen(QColor(200, 90, 0), 1, Qt::DashLine));
    QCPLegend* lg = legend;
    if (k > 0) {
      lg = new QCPLegend;
      r->insetLayout()->addElement(lg, Qt::AlignTop | Qt::AlignRight);
      lg->setLayer("legend");
    }
    lg->setVisible(true);
    lg->setFont(QFont(font().family(), 7));
    lg->setBrush(QColor(255, 255, 255, 200));
    lg->setRowSpacing(-3);
    lg->setMargins(QMargins(3, 2, 3, 2));  // compact: a legend of 8 runs fits a 1360x700 window's panels
    lg->setColumnSpacing(4);
    lg->setFillOrder(QCPLayoutGrid::foColumnsFirst);
    lg->setWrap(kLegendColumns);
    if (panels_[k].traces.size() > 1)
      for (const auto& t : panels_[k].traces) {  // the line-style key: grey, no data
        auto* key = addGraph(r->axis(QCPAxis::atBottom), r->axis(QCPAxis::atLeft));
        QPen pen(QColor(90, 90, 90), 1.0, t.style);
        pen.setCosmetic(true);
        key->setPen(pen);
        key->setName(t.label);
        key->addToLegend(lg);
      }
    legends_.push_back(lg);
    cursor_a_.push_back(a);
    cursor_b_.push_back(b);
    rects_.push_back(r);
  }
  // The lowest panel also holds the time axis' numbers and label (~35 px): a larger share keeps
  // its data area as tall as the others'.
  if (panels_.size() > 1) plotLayout()->setRowStretchFactor(static_cast<int>(panels_.size()) - 1, 1.35);
  setAutoAddPlottableToLegend(false);
  setContextMenuPolicy(Qt::CustomContextMenu);
  connect(this, &QWidget::customContextMenuRequested, this, [this](const QPoint& at) {
    QMenu* m = make_context_menu();
    m->setAttribute(Qt::WA_DeleteOnClose);
    m->popup(mapToGlobal(at));  // not exec(): no nested event loop
  });
  connect(this, &QCustomPlot::selectionChangedByUser, this, &StackedPlot::on_selection);
  connect(this, &QCustomPlot::mousePress, this, [this](QMouseEvent* e) {
    const int which = e->modifiers() & Qt::ControlModifier ? 0 : e->modifiers() & Qt::ShiftModifier ? 1 : -1;
    if (which < 0) return;
    for (auto* r : rects_)
      if (r->rect().contains(e->pos())) {
        emit cursorClicked(which, r->axis(QCPAxis::atBottom)->pixelToCoord(e->pos().x()));
        return;
      }
  });
}

void StackedPlot::on_selection() {
  for (auto* r : rects_) {
    const bool x = r->axis(QCPAxis::atBottom)->selectedParts() != QCPAxis::spNone;
    const bool y = r->axis(QCPAxis::atLeft)->selectedParts() != QCPAxis::spNone;
    const Qt::Orientations o = x ? Qt::Horizontal : y ? Qt::Vertical : (Qt::Horizontal | Qt::Vertical);
    r->setRangeDrag(o);
    r->setRangeZoom(o);
  }
}

void StackedPlot::touched(int id) {
  const auto it = live_.find(id);
  if (it != live_.end() && it->second)
    live_dirty_ = true;
  else
    full_pending_ = true;
}

void StackedPlot::add_run(int id, const QString& name, const QColor& colour, bool live) {
  auto& per_panel = graphs_[id];
  per_panel.assign(panels_.size(), {});
  auto& series = series_[id];
  series.clear();
  live_[id] = live;
  touched(id);
  // Made on their layer: moving a graph between layers would invalidate the other runs' buffer.
  if (live) setCurrentLayer(live_layer_);
  for (std::size_t k = 0; k < panels_.size(); ++k)
    for (const auto& t : panels_[k].traces) {
      auto* g = addGraph(rects_[k]->axis(QCPAxis::atBottom), rects_[k]->axis(QCPAxis::atLeft));
      // Width 1: Qt's raster engine then strokes with its cosmetic line stroker. A wider pen (it was
      // 1.2) goes through QStroker + polygon fill, many times slower (figures: docs/gui-benchmark.md).
      QPen pen(colour, 1.0, t.style);
      pen.setCosmetic(true);
      g->setPen(pen);
      g->setAdaptiveSampling(true);
      if (per_panel[k].empty()) g->addToLegend(legends_[k]);  // one entry per run: its colour
      per_panel[k].push_back(g);
      series.emplace_back(g, max_points_);
    }
  setCurrentLayer("main");
  names_[id] = name;
  baseline_[id] = false;
  rename_run(id, name);
}

void StackedPlot::set_run_live(int id, bool live) {
  auto it = graphs_.find(id);
  if (it == graphs_.end() || live_[id] == live) return;
  live_[id] = live;
  for (auto& panel : it->second)
    for (auto* g : panel) g->setLayer(live ? live_layer_ : layer("main"));
  full_pending_ = true;
}

QString StackedPlot::graph_name(int id, std::size_t panel, std::size_t trace) const {
  QString name = names_.at(id);
  if (baseline_.at(id)) name += tr(" (baseline)");
  if (trace > 0) return name + ": " + panels_[panel].traces[trace].label;  // not in the legend
  return QFontMetrics(legends_[panel]->font()).elidedText(name, Qt::ElideMiddle, kLegendWidth_px);
}

void StackedPlot::set_run_baseline(int id, bool baseline) {
  auto it = graphs_.find(id);
  if (it == graphs_.end() || baseline_[id] == baseline) return;
  baseline_[id] = baseline;
  touched(id);
  for (auto& panel : it->second)
    for (auto* g : panel) {
      g->setScatterStyle(baseline ? QCPScatterStyle(QCPScatterStyle::ssDiamond, g->pen().color(), 6)
                                  : QCPScatterStyle(QCPScatterStyle::ssNone));
      g->setScatterSkip(baseline ? kBaselineMarkerSkip : 0);
    }
  rename_run(id, names_[id]);
}

void StackedPlot::remove_run(int id) {
  auto it = graphs_.find(id);
  if (it == graphs_.end()) return;
  touched(id);
  // A plottable removes itself only from the plot's default legend: the panels' own go first.
  for (std::size_t k = 0; k < it->second.size(); ++k)
    for (auto* g : it->second[k]) {
      g->removeFromLegend(legends_[k]);
      removeGraph(g);
    }
  graphs_.erase(it);
  names_.erase(id);
  baseline_.erase(id);
  series_.erase(id);
  live_.erase(id);
}

void StackedPlot::set_run_visible(int id, bool visible) {
  auto it = graphs_.find(id);
  if (it == graphs_.end()) return;
  if (it->second.front().front()->visible() != visible) touched(id);
  for (std::size_t k = 0; k < it->second.size(); ++k) {
    for (auto* g : it->second[k]) g->setVisible(visible);
    auto* first = it->second[k].front();  // the run's one legend entry
    if (visible)
      first->addToLegend(legends_[k]);
    else
      first->removeFromLegend(legends_[k]);
  }
}

void StackedPlot::rename_run(int id, const QString& name) {
  auto it = graphs_.find(id);
  if (it == graphs_.end()) return;
  touched(id);
  names_[id] = name;
  for (std::size_t k = 0; k < panels_.size(); ++k)
    for (std::size_t j = 0; j < panels_[k].traces.size(); ++j)
      it->second[k][j]->setName(graph_name(id, k, j));
}

void StackedPlot::append(int id, const std::vector<model::Sample>& batch) {
  auto it = series_.find(id);
  if (it == series_.end() || batch.empty()) return;
  touched(id);
  QVector<double> keys(static_cast<qsizetype>(batch.size()));
  QVector<double> values(keys.size());
  for (std::size_t i = 0; i < batch.size(); ++i) keys[static_cast<qsizetype>(i)] = batch[i].t_s;
  std::size_t g = 0;
  for (std::size_t k = 0; k < panels_.size(); ++k)
    for (std::size_t j = 0; j < panels_[k].traces.size(); ++j, ++g) {
      const auto field = panels_[k].traces[j].field;
      for (std::size_t i = 0; i < batch.size(); ++i) values[static_cast<qsizetype>(i)] = batch[i].*field;
      it->second[g].append(keys, values);
    }
}

std::vector<QCPGraph*> StackedPlot::graphs(int id, int k) const {
  auto it = graphs_.find(id);
  if (it == graphs_.end()) return {};
  return it->second[static_cast<std::size_t>(k)];
}

void StackedPlot::set_x_range(const QCPRange& r) {
  rects_.front()->axis(QCPAxis::atBottom)->setRange(r);
}

void StackedPlot::autoscale_y() {
  // From each series' cached value range: QCPAxis::rescale would scan every point of every graph
  // (40 graphs x 10 000 points with 8 paper runs) on each batch of samples.
  std::size_t first = 0;  // panel k's first series of a run (series are panel-major)
  for (std::size_t k = 0; k < rects_.size(); first += panels_[k].traces.size(), ++k) {
    QCPAxis* y = rects_[k]->axis(QCPAxis::atLeft);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto& [id, per_panel] : graphs_) {
      const auto& series = series_.at(id);
      for (std::size_t j = 0; j < per_panel[k].size(); ++j) {
        double a = 0, b = 0;
        if (per_panel[k][j]->visible() && series[first + j].value_range(a, b)) {
          lo = std::min(lo, a);
          hi = std::max(hi, b);
        }
      }
    }
    if (lo > hi) continue;  // nothing shown: the axis stays
    QCPRange range(lo, hi);
    if (lo == hi) range = QCPRange(lo - 0.5 * y->range().size(), lo + 0.5 * y->range().size());  // flat
    const double pad = 0.05 * (range.size() > 0 ? range.size() : 1.0);
    y->setRange(range.lower - pad, range.upper + pad);
  }
}

void StackedPlot::updateLayout() {
  QCustomPlot::updateLayout();
  if (fit_legends()) QCustomPlot::updateLayout();
}

bool StackedPlot::fit_legends() {
  bool changed = false;
  for (std::size_t k = 0; k < legends_.size(); ++k) {
    QCPLegend* lg = legends_[k];
    if (lg->itemCount() == 0) continue;
    int widest = 1;
    for (int i = 0; i < lg->itemCount(); ++i)
      if (auto* item = lg->item(i)) widest = std::max(widest, item->minimumOuterSizeHint().width());
    const int room = rects_[k]->rect().width() - 24;  // the inset margins, the legend border and padding
    const int columns = std::clamp(room / (widest + lg->columnSpacing()), 1, kLegendColumns);
    if (columns != lg->wrap()) {
      lg->setWrap(columns);
      lg->setFillOrder(lg->fillOrder(), true);  // re-flows the entries
      changed = true;
    }
  }
  return changed;
}

void StackedPlot::set_legend_place(LegendPlace p) {
  legend_place_ = p;
  full_pending_ = true;
  Qt::Alignment a = Qt::AlignTop | Qt::AlignRight;
  if (p == LegendPlace::top_left) a = Qt::AlignTop | Qt::AlignLeft;
  if (p == LegendPlace::bottom_left) a = Qt::AlignBottom | Qt::AlignLeft;
  if (p == LegendPlace::bottom_right) a = Qt::AlignBottom | Qt::AlignRight;
  for (std::size_t k = 0; k < legends_.size(); ++k) {
    legends_[k]->setVisible(p != LegendPlace::hidden);
    auto* inset = rects_[k]->insetLayout();
    for (int i = 0; i < inset->elementCount(); ++i)
      if (inset->elementAt(i) == legends_[k]) inset->setInsetAlignment(i, a);
  }
  replot(rpQueuedReplot);
}

QMenu* StackedPlot::make_context_menu() {
  auto* m = new QMenu(this);
  const std::pair<const char*, LegendPlace> places[] = {{"Legend top right", LegendPlace::top_right},
                                                        {"Legend top left", LegendPlace::top_left},
                                                        {"Legend bottom left", LegendPlace::bottom_left},
                                                        {"Legend bottom right", LegendPlace::bottom_right},
                                                        {"Hide legend", LegendPlace::hidden}};
  auto* group = new QActionGroup(m);
  for (const auto& [text, place] : places) {
    QAction* a = m->addAction(tr(text));
    a->setCheckable(true);
    a->setChecked(place == legend_place_);
    group->addAction(a);
    connect(a, &QAction::triggered, this, [this, place] { set_legend_place(place); });
  }
  m->addSeparator();
  m->addAction(tr("Autoscale"), this, [this] {
    autoscale_y();
    replot(rpQueuedReplot);
  });
  m->addAction(tr("Copy image"), this, [this] { QApplication::clipboard()->setPixmap(toPixmap()); });
  return m;
}

void StackedPlot::set_band(int k, double half_width) {
  auto* r = rects_[static_cast<std::size_t>(k)];
  if (!band_) {
    band_ = new QCPItemRect(this);
    band_->setClipAxisRect(r);
    for (auto* p : {band_->topLeft, band_->bottomRight}) {
      p->setAxes(r->axis(QCPAxis::atBottom), r->axis(QCPAxis::atLeft));
      p->setAxisRect(r);
      p->setTypeX(QCPItemPosition::ptAxisRectRatio);
      p->setTypeY(QCPItemPosition::ptPlotCoords);
    }
    band_->setPen(QPen(QColor(120, 120, 120), 1, Qt::DotLine));
    band_->setBrush(QColor(120, 160, 255, 40));
    band_->setSelectable(false);
  }
  if (band_->topLeft->coords().y() == half_width) return;
  full_pending_ = true;
  band_->topLeft->setCoords(0.0, half_width);
  band_->bottomRight->setCoords(1.0, -half_width);
}

void StackedPlot::set_cursors(double t_a, double t_b) {
  full_pending_ = true;
  for (std::size_t k = 0; k < rects_.size(); ++k) {
    cursor_a_[k]->setVisible(std::isfinite(t_a));
    cursor_b_[k]->setVisible(std::isfinite(t_b));
    if (std::isfinite(t_a)) {
      cursor_a_[k]->point1->setCoords(t_a, 0.0);
      cursor_a_[k]->point2->setCoords(t_a, 1.0);
    }
    if (std::isfinite(t_b)) {
      cursor_b_[k]->point1->setCoords(t_b, 0.0);
      cursor_b_[k]->point2->setCoords(t_b, 1.0);
    }
  }
}

void StackedPlot::set_display_units(const DisplayUnits& units) {
  for (std::size_t k = 0; k < panels_.size(); ++k)
    set_axis_display(rects_[k]->axis(QCPAxis::atLeft), units.label(panels_[k].y_label),
                     units.label_factor(panels_[k].y_label));
}

std::vector<QCPRange> StackedPlot::view() const {
  std::vector<QCPRange> v;
  for (auto* r : rects_) {
    v.push_back(r->axis(QCPAxis::atBottom)->range());
    v.push_back(r->axis(QCPAxis::atLeft)->range());
  }
  return v;
}

bool StackedPlot::only_live() const {
  return live_dirty_ && !full_pending_ && size() == drawn_size_ && view() == drawn_view_;
}

void StackedPlot::queue_replot() {
  if (mReplotQueued) return;  // a full replot is on its way: it draws everything
  if (!only_live()) {
    replot(rpQueuedReplot);
    return;
  }
  if (partial_queued_) return;
  partial_queued_ = true;
  QTimer::singleShot(0, this, [this] {
    partial_queued_ = false;
    if (mReplotQueued || !live_dirty_) return;  // drawn already, or a full replot comes
    if (!only_live() || !replot_live_layers()) replot();
  });
}

void StackedPlot::flush_replot() {
  if (partial_queued_ && !mReplotQueued && only_live()) replot_live_layers();  // the timer then finds it done
}

bool StackedPlot::replot_live_layers() {
  // Each layer's paint buffer as QCustomPlot::setupPaintBuffers assigns them.
  QCPLayer* legend_layer = layer("legend");
  int b = 0, live_i = -1, legend_i = -1;
  for (int i = 0; i < layerCount(); ++i) {
    if (layer(i)->mode() != QCPLayer::lmBuffered) continue;
    ++b;
    if (layer(i) == live_layer_) live_i = b;
    if (layer(i) == legend_layer) legend_i = b;
    if (i + 1 < layerCount() && layer(i + 1)->mode() == QCPLayer::lmLogical) ++b;
  }
  if (live_i < 0 || legend_i < 0 || mPaintBuffers.size() <= std::max(live_i, legend_i)) return false;
  // Adding or removing a graph or legend entry invalidates its layer's buffer: those two are
  // redrawn here; any other buffer invalidated takes a full replot.
  for (int i = 0; i < mPaintBuffers.size(); ++i)
    if (i != live_i && i != legend_i && mPaintBuffers[i]->invalidated()) return false;
  partial_ = true;
  emit beforeReplot();
  updateLayout();  // places new legend entries (the axes did not move)
  mPaintBuffers[live_i]->setInvalidated(false);
  mPaintBuffers[legend_i]->setInvalidated(false);
  live_layer_->replot();  // clears and redraws its buffer, then update(): composed at the next paint
  legend_layer->replot();
  live_dirty_ = false;
  ++live_replots_;
  emit afterReplot();
  partial_ = false;
  return true;
}

}  // namespace smc::ui
