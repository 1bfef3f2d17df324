// MainWindow: running, live tuning, exports and sessions.
#include <QDir>
#include <QFile>
#include <QItemSelectionModel>
#include <QRegularExpression>
#include <QStatusBar>
#include <QTableView>

#include "model/scenario_io.h"
#include "ui/cursors.h"
#include "ui/main_window.h"
#include "ui/metrics_table.h"
#include "ui/plot_panels.h"
#include "ui/recording_source.h"
#include "ui/run_feed.h"
#include "ui/scenario_panel.h"
#include "ui/target_panel.h"

namespace smc::ui {

bool MainWindow::start_run() {
  if (!panel_->valid()) return false;
  start(panel_->scenario(), false);
  return true;
}

bool MainWindow::run_all_controllers() {
  if (!panel_->valid()) return false;
  for (const auto& c : control::kControllers) {
    if (!c.paper) continue;
    const auto k = c.kind;
    model::Scenario s = panel_->scenario();
    s.controller = k;
    s.name = std::string("paper-") + control::controller_name(k);
    start(s, false);
  }
  return true;
}

void MainWindow::stop_run() {
  sims_->stop_all();
  update_actions();
}

bool MainWindow::load_run_into_editor(int id) {
  const Run* r = runs_.find(id);
  if (!r) return false;
  panel_->setScenario(r->scenario);
  statusBar()->showMessage(tr("%1 loaded into the editor").arg(r->name), 5000);
  return true;
}

void MainWindow::start(const model::Scenario& s, bool live, const QString& name, QColor colour) {
  sims_->push({s, live, name, colour});
  update_actions();
}

void MainWindow::on_finished(int id, const RunEnd& end) {
  if (target_->hardware_run() < 0) status_timer_.stop();  // a hardware run still shows
  if (runs_.find(id) && !end.message.isEmpty()) error(tr("Run"), end.message);
  update_status();
  emit runFinished(id);
}

void MainWindow::on_scenario_changed() {
  update_actions();
  refresh_stale();
}

void MainWindow::refresh_stale() {
  // The live run (the latest one auto re-run made) against what the editor holds now.
  const Run* live = nullptr;
  for (const auto& r : runs_.runs())
    if (r->live && !r->baseline) live = r.get();
  bool stale = false;
  if (live && auto_rerun_->isChecked()) {
    stale = !panel_->valid() ||
            model::scenario_to_json(panel_->scenario()) != model::scenario_to_json(live->scenario);
    runs_.set_stale(live->id, stale);
  }
  if (!stale) return plots_->show_banner({});
  plots_->show_banner(panel_->valid()
                          ? tr("Stale: the plot shows %1, not the edited values. Press Return or leave the "
                               "field to simulate them.")
                                .arg(live->name)
                          : tr("Stale: the plot shows %1; the editor has an invalid value, which is never "
                               "simulated: %2")
                                .arg(live->name, panel_->errors().value(0)));
}

void MainWindow::on_scenario_committed() {
  if (!auto_rerun_->isChecked() || !panel_->valid()) return;
  // Leading edge: when nothing runs, the edit is simulated at once (a paper run takes a few ms, so
  // waiting out the debounce would be most of the latency). Edits arriving while a run is in
  // flight are coalesced by the debounce timer (restarted by each): the last one wins.
  if (!sims_->running() && !sims_->queued() && !debounce_.isActive()) {
    on_debounce();
    return;
  }
  debounce_.start();
}

void MainWindow::on_debounce() {
  if (!panel_->valid()) return;
  sims_->rerun_live(panel_->scenario());
  update_actions();
}

QString MainWindow::load_scenario_file(const QString& path) {
  auto r = model::load_scenario_file(path.toStdString());
  if (auto* e = std::get_if<std::string>(&r)) return QString::fromStdString(*e);
  panel_->setScenario(std::get<model::Scenario>(r));
  if (!panel_->valid()) return panel_->errors().join('\n');
  return {};
}

QString MainWindow::open_recording(const QString& path) {
  if (QString e = recordings_->open(path, panel_->scenario()); !e.isEmpty()) return e;
  if (!recordings_->ignored().isEmpty())
    statusBar()->showMessage(tr("%1: not plotted: %2").arg(path, recordings_->ignored().join("; ")), 10000);
  return {};
}

QString MainWindow::import_reference_csv(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return tr("cannot open '%1': %2").arg(path, f.errorString());
  const QByteArray text = f.readAll();
  auto t = model::parse_reference_table_csv(
      std::string_view(text.constData(), static_cast<std::size_t>(text.size())));
  if (auto* e = std::get_if<std::string>(&t))
    return QStringLiteral("%1: %2").arg(path, QString::fromStdString(*e));
  panel_->setReferenceTable(std::get<model::OwnedReferenceTable>(std::move(t)));
  if (!panel_->valid()) return panel_->errors().join('\n');
  return {};
}

int MainWindow::selected_run() const {
  const auto rows =
      run_view_->selectionModel() ? run_view_->selectionModel()->selectedRows() : QModelIndexList{};
  if (!rows.isEmpty()) return runs_.id_at(rows.front().row());
  return runs_.runs().empty() ? -1 : runs_.runs().back()->id;
}

TimeRange MainWindow::export_range() const {
  if (!visible_range_->isChecked()) return {};
  const auto r = plots_->main_figure()->x_range();
  return {r.lower, r.upper};
}

QString MainWindow::export_csv(int id, const QString& path) {
  const Run* r = runs_.find(id);
  return r ? ui::export_csv(*r, path, export_range(), units_) : tr("no such run");
}

QString MainWindow::export_mat(int id, const QString& path) {
  const Run* r = runs_.find(id);
  return r ? ui::export_mat(*r, path, export_range()) : tr("no such run");
}

QString MainWindow::export_plot(const QString& path) {
  QCustomPlot* p = plots_->current_plot();
  return p ? ui::export_plot(p, path) : tr("no plot");
}

QString MainWindow::export_all(const QString& dir) {
  if (!QDir().mkpath(dir)) return tr("cannot create '%1'").arg(dir);
  const QDir d(dir);
  for (const auto& r : runs_.runs()) {
    if (!r->complete) continue;
    const QString base =
        d.filePath(QStringLiteral("run%1-%2")
                       .arg(r->id)
                       .arg(QString::fromUtf8(control::controller_name(r->scenario.controller))));
    if (QString e = ui::export_csv(*r, base + ".csv", export_range(), units_); !e.isEmpty()) return e;
    if (QString e = ui::export_mat(*r, base + ".mat", export_range()); !e.isEmpty()) return e;
  }
  plots_->refresh_all();
  for (const char* ext : {"png", "pdf", "svg"})
    if (QString e = ui::export_plot(plots_->main_figure(), d.filePath(QStringLiteral("plots.%1").arg(ext)),
                                    1200, 900);
        !e.isEmpty())
      return e;
  metrics_->clearSelection();
  return write_file_atomic(d.filePath("metrics.tsv"), metrics_->to_tsv().toUtf8());
}

Session MainWindow::session() const {
  Session s;
  s.scenario = panel_->scenario();
  for (const auto& r : runs_.runs()) {
    if (!r->complete) continue;
    s.runs.push_back({r->name, r->colour, r->visible, r->baseline, r->scenario, true, r->samples, r->hardware,
                      r->end_reason});
  }
  const auto x = plots_->main_figure()->x_range();
  s.view = {x.lower, x.upper, plots_->currentIndex(), cursors_->t_a(), cursors_->t_b(), plots_->frozen()};
  return s;
}

QString MainWindow::save_session(const QString& path, bool with_data) {
  if (QString e = save_session_file(path, session(), with_data); !e.isEmpty()) return e;
  add_recent(path);
  return {};
}

QString MainWindow::open_session(const QString& path) {
  auto loaded = load_session_file(path);
  if (auto* e = std::get_if<QString>(&loaded)) return *e;
  Session& s = std::get<Session>(loaded);
  stop_run();
  runs_.clear();
  panel_->setScenario(s.scenario);
  for (auto& sr : s.runs) {
    if (sr.has_data) {
      Run r;
      r.name = sr.name;
      r.colour = sr.colour;
      r.scenario = sr.scenario;
      r.samples = std::move(sr.samples);
      r.metrics = metrics_of(r.scenario, r.samples);
      r.baseline = sr.baseline;
      r.hardware = sr.hardware;
      r.end_reason = sr.end_reason;
      r.complete = true;
      const int id = runs_.add(std::move(r));
      runs_.set_visible(id, sr.visible);
    } else if (!sr.hardware) {  // a hardware run without its data cannot be regenerated: dropped
      sims_->push({sr.scenario, false, sr.name, sr.colour, sr.baseline, sr.visible});  // re-simulated
    }
  }
  metrics_->refresh(runs_);
  freeze_->setChecked(s.view.frozen);
  plots_->setCurrentIndex(s.view.tab);
  cursors_->set_cursor(0, s.view.cursor_a_s);
  cursors_->set_cursor(1, s.view.cursor_b_s);
  if (!s.view.frozen) plots_->autoscale();
  plots_->main_figure()->set_x_range(QCPRange(s.view.t_lo_s, s.view.t_hi_s));
  plots_->replot_queued();
  add_recent(path);
  return {};
}

QImage MainWindow::screenshot() {
  plots_->refresh_all();
  return grab().toImage();
}

}  // namespace smc::ui
