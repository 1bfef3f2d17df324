#include "ui/plot_panels.h"

#include <QLabel>
#include <QTabBar>
#include <QTimer>

#include "ui/small_multiples.h"

namespace smc::ui {

using model::Sample;

namespace {
const char* const kPhaseX = QT_TRANSLATE_NOOP("PlotPanels", "s [rad/s]");
const char* const kPhaseY = QT_TRANSLATE_NOOP("PlotPanels", "ds/dt [rad/s^2]");
}  // namespace

std::vector<TraceDef> PlotPanels::main_traces() {
  return {{"theta_err [rad]", &Sample::theta_err_rad},
          {"omega_err [rad/s]", &Sample::omega_err_rad_per_s},
          {"i*_qse [A]", &Sample::i_qse_ref_A},
          {"i_qse [A]", &Sample::i_qse_A, Qt::DashLine},
          {"s [rad/s]", &Sample::s_rad_per_s}};
}

PlotPanels::PlotPanels(QWidget* parent) : QTabWidget(parent) {
  setObjectName("plots");
  const auto mt = main_traces();
  main_ = new StackedPlot({{tr("position error [rad]"), {mt[0]}},
                           {tr("speed error [rad/s]"), {mt[1]}},
                           {tr("control current [A]"), {mt[2], mt[3]}},
                           {tr("s [rad/s]"), {mt[4]}}},
                          this);
  main_->setObjectName("mainFigure");
  auto* refs = new StackedPlot(
      {{tr("position [rad]"),
        {{"theta_ref", &Sample::theta_ref_rad, Qt::DashLine}, {"theta", &Sample::theta_rad}}},
       {tr("speed [rad/s]"),
        {{"omega_ref", &Sample::omega_ref_rad_per_s, Qt::DashLine}, {"omega", &Sample::omega_rad_per_s}}}},
      this);
  auto* fric = new StackedPlot({{tr("friction torque [N m]"),
                                 {{"T_fric", &Sample::T_fric_N_m},
                                  {"T_visc", &Sample::T_visc_N_m, Qt::DashLine},
                                  {"T_wind", &Sample::T_wind_N_m, Qt::DotLine},
                                  {"T_coul", &Sample::T_coul_N_m, Qt::DashDotLine},
                                  {"T_strib", &Sample::T_strib_N_m, Qt::DashDotDotLine}}}},
                               this);
  auto* cur = new StackedPlot(
      {{tr("stator current [A]"), {{"i_ds", &Sample::i_ds_A}, {"i_qs", &Sample::i_qs_A, Qt::DashLine}}},
       {tr("rotor flux [Wb]"), {{"psi_r", &Sample::psi_r_Wb}}}},
      this);
  figures_ = {main_, refs, fric, cur};
  phase_ = new QCustomPlot(this);
  phase_->setObjectName("phaseFigure");
  phase_->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  phase_->xAxis->setLabel(tr(kPhaseX));
  phase_->yAxis->setLabel(tr(kPhaseY));
  phase_->legend->setVisible(true);
  phase_->legend->setFont(QFont(font().family(), 7));
  phase_->legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
  phase_->legend->setWrap(StackedPlot::kLegendColumns);
  addTab(main_, tr("Errors and control"));
  addTab(refs, tr("References"));
  addTab(phase_, tr("Phase portrait"));
  addTab(fric, tr("Friction"));
  addTab(cur, tr("Currents and flux"));
  // One time axis: moving it in any figure moves all of them (the hidden ones are drawn when shown).
  for (auto* f : figures_)
    connect(f, &StackedPlot::xRangeChanged, this, [this, f](const QCPRange& r) {
      for (auto* o : figures_)
        if (o != f && o->x_range() != r) o->set_x_range(r);
      if (side_) side_->set_x_range(r);
      replot_queued();
    });
  connect(this, &QTabWidget::currentChanged, this, &PlotPanels::on_tab_shown);
  banner_ = new QLabel(this);  // after the figures: drawn over them
  banner_->setObjectName("staleBanner");
  banner_->setWordWrap(true);
  banner_->setStyleSheet(
      "background: #fff0c0; color: #603000; padding: 3px; border-bottom: 1px solid #c0a060;");
  banner_->setVisible(false);
}

void PlotPanels::add_side_by_side(const RunListModel& runs) {
  side_ = new SmallMultiples(runs, main_traces(), this);
  side_->set_x_range(main_->x_range());
  addTab(side_, tr("Side by side"));
  connect(side_, &SmallMultiples::xRangeChanged, this, [this](const QCPRange& r) { main_->set_x_range(r); });
  banner_->raise();
}

void PlotPanels::runs_changed() {
  if (!side_) return;
  side_->mark_dirty();
  if (current_plot() != side_ || side_queued_) return;
  side_queued_ = true;  // one rebuild per batch of changes
  QTimer::singleShot(0, side_, [this] {
    side_queued_ = false;
    side_->rebuild_if_dirty();
  });
}

void PlotPanels::show_banner(const QString& text) {
  if (text.isEmpty()) {
    banner_->setVisible(false);
    return;
  }
  banner_->setText(text);
  place_banner();
  banner_->raise();
  banner_->setVisible(true);
}

void PlotPanels::place_banner() {
  const int top = tabBar()->geometry().bottom() + 1;
  banner_->setGeometry(0, top, width(), banner_->heightForWidth(width()));
}

void PlotPanels::resizeEvent(QResizeEvent* e) {
  QTabWidget::resizeEvent(e);
  if (banner_->isVisible()) place_banner();
}

std::vector<QCustomPlot*> PlotPanels::all_plots() const {
  std::vector<QCustomPlot*> out(figures_.begin(), figures_.end());
  out.push_back(phase_);
  return out;
}

void PlotPanels::on_tab_shown() {
  QCustomPlot* p = current_plot();
  if (side_ && p == side_) side_->rebuild_if_dirty();
  auto it = stale_.find(p);
  if (!p || it == stale_.end()) return;
  const bool rescale = it->second && !frozen_;
  stale_.erase(it);
  if (rescale) {
    if (auto* sp = qobject_cast<StackedPlot*>(p))
      sp->autoscale_y();
    else
      p->rescaleAxes(true);
  }
  p->replot(QCustomPlot::rpQueuedReplot);
}

void PlotPanels::refresh_all() {
  if (side_) side_->rebuild_if_dirty();
  for (auto* p : all_plots()) {
    auto it = stale_.find(p);
    if (it != stale_.end() && it->second && !frozen_) {
      if (auto* sp = qobject_cast<StackedPlot*>(p))
        sp->autoscale_y();
      else
        p->rescaleAxes(true);
    }
    p->replot();
  }
  stale_.clear();
}

void PlotPanels::add_run(int id, const QString& name, const QColor& colour, bool live) {
  for (auto* f : figures_) f->add_run(id, name, colour, live);
  auto* c = new QCPCurve(phase_->xAxis, phase_->yAxis);
  c->setPen(QPen(colour, 1.0));
  c->setName(name);
  phase_runs_[id] = {c, 0.0, 0.0, false};
  runs_changed();
}

void PlotPanels::set_run_live(int id, bool live) {
  for (auto* f : figures_) f->set_run_live(id, live);
}

void PlotPanels::remove_run(int id) {
  names_.erase(id);
  runs_changed();
  for (auto* f : figures_) f->remove_run(id);
  if (auto it = phase_runs_.find(id); it != phase_runs_.end()) {
    phase_->removePlottable(it->second.curve);
    phase_runs_.erase(it);
  }
  replot_queued();
}

void PlotPanels::clear() {
  std::vector<int> ids;
  for (const auto& [id, pr] : phase_runs_) ids.push_back(id);
  for (int id : ids) remove_run(id);
}

void PlotPanels::set_run_visible(int id, bool visible) {
  const auto shown_graphs = main_->graphs(id, 0);
  const bool changed = !shown_graphs.empty() && shown_graphs.front()->visible() != visible;
  for (auto* f : figures_) f->set_run_visible(id, visible);
  if (auto it = phase_runs_.find(id); it != phase_runs_.end()) {
    it->second.curve->setVisible(visible);
    if (visible)
      it->second.curve->addToLegend();
    else
      it->second.curve->removeFromLegend();
  }
  if (changed) runs_changed();
  // The y axes fit what is shown: hiding a chattering run (sgn's +-9 A) gives the others the whole
  // current axis.
  if (changed && !frozen_) fit_y_shown_mark_others();
  replot_queued();
}

void PlotPanels::fit_y_shown_mark_others() {
  QCustomPlot* shown = current_plot();
  for (auto* p : all_plots())
    if (p != shown) stale_[p] = true;
  if (auto* sp = qobject_cast<StackedPlot*>(shown))
    sp->autoscale_y();
  else if (shown)
    shown->rescaleAxes(true);
}

void PlotPanels::rename_run(int id, const QString& name) {
  // Called for every run whenever a run or a baseline comes or goes: only a new name costs.
  if (auto it = names_.find(id); it != names_.end() && it->second == name) return;
  names_[id] = name;
  runs_changed();
  for (auto* f : figures_) f->rename_run(id, name);
  if (auto it = phase_runs_.find(id); it != phase_runs_.end())
    it->second.curve->setName(
        QFontMetrics(phase_->legend->font()).elidedText(name, Qt::ElideMiddle, StackedPlot::kLegendWidth_px));
  replot_queued();
}

void PlotPanels::set_run_baseline(int id, bool baseline) {
  for (auto* f : figures_) f->set_run_baseline(id, baseline);
  if (auto it = phase_runs_.find(id); it != phase_runs_.end()) {
    auto* c = it->second.curve;
    c->setScatterStyle(baseline ? QCPScatterStyle(QCPScatterStyle::ssDiamond, c->pen().color(), 6)
                                : QCPScatterStyle(QCPScatterStyle::ssNone));
    c->setScatterSkip(baseline ? StackedPlot::kBaselineMarkerSkip : 0);
  }
  replot_queued();
}

void PlotPanels::append(int id, const std::vector<model::Sample>& batch) {
  for (auto* f : figures_) f->append(id, batch);
  runs_changed();
  auto it = phase_runs_.find(id);
  if (it == phase_runs_.end()) return;
  auto& pr = it->second;
  QVector<double> t, x, y;
  t.reserve(static_cast<qsizetype>(batch.size()));
  x.reserve(t.capacity());
  y.reserve(t.capacity());
  for (const auto& s : batch) {
    // ds/dt by the backward difference of consecutive samples (curve parameter: time).
    if (pr.has_prev && s.t_s > pr.t_prev) {
      t << s.t_s;
      x << s.s_rad_per_s;
      y << (s.s_rad_per_s - pr.s_prev) / (s.t_s - pr.t_prev);
    }
    pr.t_prev = s.t_s;
    pr.s_prev = s.s_rad_per_s;
    pr.has_prev = true;
  }
  pr.curve->addData(t, x, y, true);
}

int PlotPanels::phase_points(int id) const {
  auto it = phase_runs_.find(id);
  return it == phase_runs_.end() ? 0 : it->second.curve->dataCount();
}

void PlotPanels::set_cursors(double t_a, double t_b) {
  for (auto* f : figures_) f->set_cursors(t_a, t_b);
  replot_queued();
}

void PlotPanels::follow(double t_lo, double t_hi) {
  t_lo_ = t_lo;
  t_hi_ = t_hi;
  if (!frozen_) {
    // x for all (cheap); y only for the figure on screen: the others when their tab is shown.
    if (t_hi_ > t_lo_) main_->set_x_range(QCPRange(t_lo_, t_hi_));
    fit_y_shown_mark_others();
  }
  replot_queued();
}

void PlotPanels::autoscale() {
  if (t_hi_ > t_lo_) main_->set_x_range(QCPRange(t_lo_, t_hi_));  // the others follow
  for (auto* f : figures_) f->autoscale_y();
  phase_->rescaleAxes(true);
  for (auto& [p, rescale] : stale_) rescale = false;
}

void PlotPanels::release_replots() {
  if (!held_) return;
  held_ = false;
  if (held_pending_) replot_queued();
  held_pending_ = false;
}

void PlotPanels::replot_queued() {
  if (held_) {
    held_pending_ = true;
    return;
  }
  QCustomPlot* shown = current_plot();
  for (auto* p : all_plots()) {
    if (p == shown) {
      if (auto* sp = qobject_cast<StackedPlot*>(p))
        sp->queue_replot();  // only the live run's layers when nothing else changed
      else
        p->replot(QCustomPlot::rpQueuedReplot);
    } else
      stale_.try_emplace(p, false);  // keeps a pending autoscale
  }
}

void PlotPanels::flush_replots() {
  if (auto* sp = qobject_cast<StackedPlot*>(current_plot()); sp && !held_) sp->flush_replot();
}

QCustomPlot* PlotPanels::current_plot() const {
  return qobject_cast<QCustomPlot*>(currentWidget());
}

void PlotPanels::set_display_units(const DisplayUnits& units) {
  for (auto* f : figures_) f->set_display_units(units);
  set_axis_display(phase_->xAxis, units.label(tr(kPhaseX)), units.label_factor(tr(kPhaseX)));
  set_axis_display(phase_->yAxis, units.label(tr(kPhaseY)), units.label_factor(tr(kPhaseY)));
  replot_queued();  // the hidden figures when shown
}

}  // namespace smc::ui
