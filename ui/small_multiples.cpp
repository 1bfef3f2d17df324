#include "ui/small_multiples.h"

#include <QComboBox>
#include <algorithm>

#include "ui/decimation.h"
#include "ui/run_list_model.h"

namespace smc::ui {

SmallMultiples::SmallMultiples(const RunListModel& runs, std::vector<TraceDef> traces, QWidget* parent)
    : QCustomPlot(parent), runs_(runs), traces_(std::move(traces)) {
  setObjectName("sideBySideFigure");
  setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  setNoAntialiasingOnDrag(true);
  combo_ = new QComboBox(this);  // a child over the title row (rebuild() reserves its height)
  combo_->setObjectName("sideBySideTrace");
  combo_->setToolTip(tr("The signal shown for each run"));
  for (const auto& t : traces_) combo_->addItem(t.label);
  trace_ = std::min<int>(2, static_cast<int>(traces_.size()) - 1);  // i*_qse: where sgn chatters
  combo_->setCurrentIndex(trace_);
  combo_->move(4, 2);
  connect(combo_, &QComboBox::currentIndexChanged, this, &SmallMultiples::set_trace);
}

void SmallMultiples::set_trace(int k) {
  if (k < 0 || k >= static_cast<int>(traces_.size())) return;
  trace_ = k;
  if (combo_->currentIndex() != k) combo_->setCurrentIndex(k);
  rebuild();
}

void SmallMultiples::set_x_range(const QCPRange& r) {
  x_ = r;
  for (const auto& p : panels_) p.rect->axis(QCPAxis::atBottom)->setRange(r);
}

int SmallMultiples::columns_for(int n) const {
  return std::clamp(width() / kPanelWidth_px, 1, std::max(1, n));
}

void SmallMultiples::resizeEvent(QResizeEvent* e) {
  if (!panels_.empty() && columns_for(panel_count()) != columns_) dirty_ = true;
  QCustomPlot::resizeEvent(e);
  if (dirty_ && isVisible()) rebuild();
}

void SmallMultiples::rebuild_if_dirty() {
  if (dirty_) rebuild();
}

void SmallMultiples::rebuild() {
  dirty_ = false;
  clearItems();
  clearPlottables();
  panels_.clear();
  plotLayout()->clear();  // the axis rects (and their margin groups' members)
  for (auto* g : findChildren<QCPMarginGroup*>(Qt::FindDirectChildrenOnly)) delete g;

  auto* title = new QCPTextElement(this, tr("each run on its own scale (drag or zoom the time axis of any)"),
                                   QFont(font().family(), 8));
  title->setMinimumSize(0, combo_->sizeHint().height() + 4);
  title->setTextFlags(Qt::AlignRight | Qt::AlignVCenter);
  plotLayout()->addElement(0, 0, title);
  auto* grid = new QCPLayoutGrid;
  plotLayout()->addElement(1, 0, grid);
  plotLayout()->setRowStretchFactor(0, 0.001);

  std::vector<const Run*> shown;
  for (const auto& r : runs_.runs())
    if (r->visible && !r->samples.empty()) shown.push_back(r.get());
  const int n = static_cast<int>(shown.size());
  columns_ = columns_for(n);
  if (n == 0) {
    grid->addElement(0, 0, new QCPTextElement(this, tr("No run shown")));
    replot();
    return;
  }
  std::vector<QCPMarginGroup*> column_margins;
  for (int c = 0; c < columns_; ++c) column_margins.push_back(new QCPMarginGroup(this));
  const TraceDef& t = traces_[static_cast<std::size_t>(trace_)];
  QVector<double> keys, values;
  for (int i = 0; i < n; ++i) {
    const Run& run = *shown[static_cast<std::size_t>(i)];
    auto* rect = new QCPAxisRect(this);
    grid->addElement(i / columns_, i % columns_, rect);
    rect->setMarginGroup(QCP::msLeft | QCP::msRight, column_margins[static_cast<std::size_t>(i % columns_)]);
    rect->setRangeDrag(Qt::Horizontal);
    rect->setRangeZoom(Qt::Horizontal);
    QCPAxis* x = rect->axis(QCPAxis::atBottom);
    QCPAxis* y = rect->axis(QCPAxis::atLeft);
    for (auto* a : {x, y}) a->setTickLabelFont(QFont(font().family(), 7));
    x->setRange(x_);
    x->setLabel(i + columns_ >= n ? tr("t [s]") : QString());  // the lowest of its column
    y->setLabel(i % columns_ == 0 ? t.label : QString());
    y->setLabelFont(QFont(font().family(), 7));
    auto* g = addGraph(x, y);
    QPen pen(run.colour, 1.0);
    pen.setCosmetic(true);
    g->setPen(pen);
    g->setAdaptiveSampling(true);
    keys.resize(static_cast<qsizetype>(run.samples.size()));
    values.resize(keys.size());
    for (std::size_t k = 0; k < run.samples.size(); ++k) {
      keys[static_cast<qsizetype>(k)] = run.samples[k].t_s;
      values[static_cast<qsizetype>(k)] = run.samples[k].*t.field;
    }
    MinMaxSeries series(g);  // a long run as its min/max envelope, as in the other figures
    series.append(keys, values);
    double lo = 0, hi = 0;
    if (series.value_range(lo, hi)) {
      const double pad = 0.05 * (hi > lo ? hi - lo : 1.0);
      y->setRange(lo - pad, hi + pad);
    }
    auto* name = new QCPItemText(this);
    name->setClipAxisRect(rect);
    name->position->setAxisRect(rect);
    name->position->setType(QCPItemPosition::ptAxisRectRatio);
    name->position->setCoords(0.01, 0.02);
    name->setPositionAlignment(Qt::AlignLeft | Qt::AlignTop);
    name->setText(runs_.legend_name(run.id));
    name->setColor(run.colour.darker(130));
    name->setFont(QFont(font().family(), 7, QFont::Bold));
    name->setBrush(QColor(255, 255, 255, 200));
    connect(x, qOverload<const QCPRange&>(&QCPAxis::rangeChanged), this, [this, x](const QCPRange& r) {
      if (r == x_) return;
      x_ = r;  // one time axis: the other panels follow
      for (const auto& p : panels_)
        if (p.rect->axis(QCPAxis::atBottom) != x) p.rect->axis(QCPAxis::atBottom)->setRange(r);
      emit xRangeChanged(r);
    });
    panels_.push_back({run.id, rect});
  }
  replot();
}

}  // namespace smc::ui
