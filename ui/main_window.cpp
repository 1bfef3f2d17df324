#include "ui/main_window.h"

#include <QAction>
#include <QApplication>
#include <QClipboard>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QHeaderView>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QScreen>
#include <QScrollArea>
#include <QScrollBar>
#include <QSettings>
#include <QStatusBar>
#include <QTableView>
#include <QToolBar>

#include "ui/cursors.h"
#include "ui/metrics_table.h"
#include "ui/plot_panels.h"
#include "ui/presets.h"
#include "ui/recording_source.h"
#include "ui/run_feed.h"
#include "ui/scenario_panel.h"
#include "ui/target_panel.h"

namespace smc::ui {

MainWindow::MainWindow(bool use_settings, QWidget* parent)
    : QMainWindow(parent), use_settings_(use_settings) {
  setWindowTitle(tr("SMC Workbench"));
  setWindowIcon(QIcon::fromTheme("smc-workbench"));
  panel_ = new ScenarioPanel(this);
  plots_ = new PlotPanels(this);
  plots_->add_side_by_side(runs_);
  feed_ = new RunFeed(runs_, plots_, this);
  sims_ = new SimQueue(
      *feed_, plots_,
      [this]() -> std::optional<model::Scenario> {
        if (!panel_->valid()) return std::nullopt;
        return panel_->scenario();
      },
      this);
  recordings_ = new RecordingSource(this);
  feed_->add_source(recordings_);
  setAcceptDrops(true);
  stale_banner_ = plots_->banner();  // over the plots: showing it resizes nothing
  setCentralWidget(plots_);
  build_actions();
  build_docks();
  build_target();
  build_sweep();
  build_menus();
  build_edit_menu();
  build_analysis();

  st_state_ = new QLabel(tr("idle"), this);
  st_sim_ = new QLabel(this);
  st_wall_ = new QLabel(this);
  st_rtf_ = new QLabel(this);
  for (auto* l : {st_state_, st_sim_, st_wall_, st_rtf_}) {
    l->setMinimumWidth(l == st_state_ ? 70 : 150);
    statusBar()->addPermanentWidget(l);
  }
  status_timer_.setInterval(100);
  connect(&status_timer_, &QTimer::timeout, this, &MainWindow::update_status);

  debounce_.setSingleShot(true);
  debounce_.setInterval(30);
  connect(&debounce_, &QTimer::timeout, this, &MainWindow::on_debounce);
  connect(panel_, &ScenarioPanel::changed, this, &MainWindow::on_scenario_changed);
  connect(panel_, &ScenarioPanel::committed, this, &MainWindow::on_scenario_committed);
  connect(panel_, &ScenarioPanel::committed, this, &MainWindow::record_edit);
  last_committed_ = panel_->scenario();
  connect(sims_, &SimQueue::runStarted, this, [this](int id) {
    status_timer_.start();
    update_actions();
    update_status();
    emit runStarted(id);
  });
  connect(sims_, &SimQueue::runFinished, this, &MainWindow::on_finished);
  connect(sims_, &SimQueue::idle, this, [this] {
    update_actions();
    update_status();
    emit idle();
  });
  sims_->set_pacing(pacing());
  connect(pacing_, &QComboBox::currentIndexChanged, this, [this] { sims_->set_pacing(pacing()); });

  connect(&runs_, &RunListModel::runAdded, this, [this](int id) {
    const Run* r = runs_.find(id);
    plots_->add_run(id, r->name, r->colour, r->live && !r->baseline);
    if (!r->samples.empty()) plots_->append(id, r->samples);
    if (!r->visible) plots_->set_run_visible(id, false);
    if (r->baseline) plots_->set_run_baseline(id, true);
    refresh_stale();
  });
  // A run in progress that is deleted is stopped by the feed (RunFeed).
  connect(&runs_, &RunListModel::runAboutToBeRemoved, plots_, &PlotPanels::remove_run);
  connect(&runs_, &RunListModel::rowsRemoved, this, [this] {
    metrics_->refresh(runs_);
    cursors_->refresh();
    refresh_stale();
  });
  connect(&runs_, &RunListModel::runChanged, this, [this](int id) {
    const Run* r = runs_.find(id);
    plots_->set_run_visible(id, r->visible);
    plots_->rename_run(id, runs_.legend_name(id));
    plots_->set_run_baseline(id, r->baseline);
    plots_->set_run_live(id, r->live && !r->baseline);
    metrics_->refresh(runs_);
    cursors_->refresh();
  });
  connect(&runs_, &RunListModel::comparisonChanged, this, [this] {
    for (const auto& r : runs_.runs()) plots_->rename_run(r->id, runs_.legend_name(r->id));
  });
  connect(cursors_, &CursorPanel::cursorsChanged, plots_, &PlotPanels::set_cursors);
  connect(plots_->main_figure(), &StackedPlot::cursorClicked, cursors_, &CursorPanel::set_cursor);
  plots_->set_cursors(cursors_->t_a(), cursors_->t_b());
  plots_->set_phi(panel_->scenario().gains.slot_phi_rad_per_s);

  // The default fits a 1366x768 laptop screen (less its panel and the window frame), the plots
  // getting the height the docks leave; a smaller screen gets its available area (not the
  // offscreen platform's nominal 800x600 screen: the automation's screenshots keep this size).
  QSize size(1360, 700);
  if (screen() && QGuiApplication::platformName() != QLatin1String("offscreen"))
    size = size.boundedTo(screen()->availableGeometry().size());
  resize(size);
  resizeDocks({findChild<QDockWidget*>("runsDock")}, {130}, Qt::Vertical);
  resizeDocks({findChild<QDockWidget*>("runsDock"), findChild<QDockWidget*>("metricsDock")}, {540, 820},
              Qt::Horizontal);
  resizeDocks({findChild<QDockWidget*>("scenarioDock"), findChild<QDockWidget*>("cursorsDock")}, {350, 330},
              Qt::Horizontal);
  if (use_settings_) {
    QSettings st;
    restoreGeometry(st.value("window/geometry").toByteArray());
    restoreState(st.value("window/state").toByteArray());
    recent_ = st.value("recent").toStringList();
    pacing_->setCurrentIndex(st.value("pacing", 0).toInt());
    auto_rerun_->setChecked(st.value("auto_rerun", false).toBool());
    session_data_->setChecked(st.value("session_with_data", true).toBool());
  }
  rebuild_recent_menu();
  update_actions();
  update_status();
}

MainWindow::~MainWindow() = default;

void MainWindow::build_actions() {
  auto* tb = addToolBar(tr("Run"));
  tb->setObjectName("runToolbar");
  run_ = tb->addAction(QIcon::fromTheme("media-playback-start"), tr("Run"));
  run_->setShortcut(Qt::Key_F5);
  run_->setToolTip(tr("Run the scenario (F5)"));
  stop_ = tb->addAction(QIcon::fromTheme("media-playback-stop"), tr("Stop"));
  stop_->setShortcuts({QKeySequence(Qt::Key_Escape), QKeySequence(Qt::SHIFT | Qt::Key_F5)});
  stop_->setToolTip(tr("Stop the run (Esc, Shift+F5)"));
  pause_ = tb->addAction(QIcon::fromTheme("media-playback-pause"), tr("Pause"));
  pause_->setCheckable(true);
  pause_->setShortcut(Qt::Key_F6);
  pause_->setToolTip(tr("Pause / resume the run (F6)"));
  run_all_ = tb->addAction(tr("Run all controllers"));
  run_all_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_F5));
  run_all_->setToolTip(
      tr("The paper's comparison: HOSM, signum, Slotine and PPI on this scenario (Ctrl+F5)"));
  tb->addSeparator();
  tb->addWidget(new QLabel(tr(" Pacing "), tb));
  pacing_ = new QComboBox(tb);
  pacing_->setObjectName("pacing");
  pacing_->addItems({tr("as fast as possible"), tr("real time"), tr("slow motion (x0.1)")});
  tb->addWidget(pacing_);
  tb->addSeparator();
  auto_rerun_ = tb->addAction(tr("Auto re-run"));
  auto_rerun_->setCheckable(true);
  auto_rerun_->setToolTip(
      tr("Re-simulate each completed edit (Return or leaving the field, a slider move, a "
         "choice), replacing the previous live run; invalid values are never simulated"));
  freeze_ = tb->addAction(tr("Freeze view"));
  freeze_->setCheckable(true);
  freeze_->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_F));
  autoscale_ = tb->addAction(tr("Autoscale"));
  autoscale_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_0));
  clear_ = tb->addAction(QIcon::fromTheme("edit-clear"), tr("Clear"));
  clear_->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_L));
  clear_->setToolTip(
      tr("Remove every run except the pinned baselines (Ctrl+L; Edit > Undo brings them back)"));
  visible_range_ = new QAction(tr("Export visible time range only"), this);
  visible_range_->setCheckable(true);
  session_data_ = new QAction(tr("Save sessions with run data"), this);
  session_data_->setCheckable(true);
  session_data_->setChecked(true);

  connect(run_, &QAction::triggered, this, &MainWindow::start_run);
  connect(stop_, &QAction::triggered, this, &MainWindow::stop_run);
  connect(pause_, &QAction::toggled, this, [this](bool p) {
    sims_->set_paused(p);
    pause_->setText(p ? tr("Resume") : tr("Pause"));
    update_status();
  });
  connect(run_all_, &QAction::triggered, this, &MainWindow::run_all_controllers);
  connect(clear_, &QAction::triggered, this, &MainWindow::clear_runs);
  connect(auto_rerun_, &QAction::toggled, this, &MainWindow::refresh_stale);
  connect(freeze_, &QAction::toggled, plots_, &PlotPanels::set_frozen);
  connect(autoscale_, &QAction::triggered, this, [this] {
    plots_->autoscale();
    plots_->replot_queued();
  });
}

void MainWindow::build_docks() {
  auto* sd = new QDockWidget(tr("Scenario"), this);
  sd->setObjectName("scenarioDock");
  auto* scroll = new QScrollArea(sd);
  scroll->setWidget(panel_);
  scroll->setWidgetResizable(true);
  sd->setWidget(scroll);
  addDockWidget(Qt::LeftDockWidgetArea, sd);

  auto* rd = new QDockWidget(tr("Runs"), this);
  rd->setObjectName("runsDock");
  run_view_ = new QTableView(rd);
  run_view_->setObjectName("runList");
  run_view_->setModel(&runs_);
  run_view_->setSelectionBehavior(QAbstractItemView::SelectRows);
  run_view_->setSelectionMode(QAbstractItemView::SingleSelection);
  run_view_->horizontalHeader()->setStretchLastSection(true);
  run_view_->verticalHeader()->hide();
  run_view_->setWordWrap(false);  // one line a run: the dock shows more runs
  run_view_->verticalHeader()->setDefaultSectionSize(run_view_->fontMetrics().height() + 6);
  run_view_->setContextMenuPolicy(Qt::ActionsContextMenu);
  auto* del = new QAction(tr("Delete run"), run_view_);
  del->setShortcut(QKeySequence::Delete);
  del->setShortcutContext(Qt::WidgetShortcut);
  connect(del, &QAction::triggered, this, [this] {
    if (int id = selected_run(); id >= 0) runs_.remove(id);
  });
  auto* pin = new QAction(tr("Pin as baseline"), run_view_);
  connect(pin, &QAction::triggered, this, [this] {
    if (int id = selected_run(); id >= 0) runs_.set_baseline(id, !runs_.find(id)->baseline);
  });
  auto* load = new QAction(tr("Load its scenario into the editor"), run_view_);
  load->setToolTip(tr("The selected run's gains and settings into the Scenario dock, to edit from there"));
  connect(load, &QAction::triggered, this, [this] {
    if (int id = selected_run(); id >= 0) load_run_into_editor(id);
  });
  run_view_->addActions({del, pin, load});
  connect(run_view_, &QTableView::doubleClicked, this, [this](const QModelIndex& i) {
    if (i.column() != RunListModel::kName) load_run_into_editor(runs_.id_at(i.row()));  // Name: rename
  });
  rd->setWidget(run_view_);
  addDockWidget(Qt::BottomDockWidgetArea, rd);

  auto* md = new QDockWidget(tr("Metrics"), this);
  md->setObjectName("metricsDock");
  metrics_ = new MetricsTable(md);
  md->setWidget(metrics_);
  addDockWidget(Qt::BottomDockWidgetArea, md);

  auto* cd = new QDockWidget(tr("Cursors"), this);
  cd->setObjectName("cursorsDock");
  cursors_ = new CursorPanel(runs_, PlotPanels::main_traces(), cd);
  cd->setWidget(cursors_);
  addDockWidget(Qt::RightDockWidgetArea, cd);
}

void MainWindow::build_target() {
  auto* td = new QDockWidget(tr("Target"), this);
  td->setObjectName("targetDock");
  target_ = new TargetPanel(panel_, *feed_, use_settings_, td);
  auto* scroll = new QScrollArea(td);
  scroll->setWidget(target_);
  scroll->setWidgetResizable(true);
  // As wide as the panel needs: the counters and messages are unreadable behind a horizontal scroll.
  scroll->setMinimumWidth(target_->sizeHint().width() + scroll->verticalScrollBar()->sizeHint().width() +
                          2 * scroll->frameWidth());
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  td->setWidget(scroll);
  addDockWidget(Qt::RightDockWidgetArea, td);
  tabifyDockWidget(findChild<QDockWidget*>("cursorsDock"), td);
  target_action_ = td->toggleViewAction();
  target_action_->setObjectName("targetAction");
  target_action_->setToolTip(tr("The Target panel: connect to a target, upload gains, run on hardware"));
  if (auto* tb = findChild<QToolBar*>("runToolbar")) {
    tb->addSeparator();
    tb->addAction(target_action_);
  }
  connect(target_, &TargetPanel::message, statusBar(), &QStatusBar::showMessage);
  // During a hardware run the status bar shows it, not the (idle) simulation's figures.
  connect(target_, &TargetPanel::hardwareRunStarted, this, [this] {
    status_timer_.start();
    update_status();
  });
  connect(target_, &TargetPanel::hardwareRunFinished, this, [this] {
    if (!sims_->running()) status_timer_.stop();
    update_status();
  });
}

void MainWindow::build_menus() {
  auto* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("Open scenario..."), this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, tr("Open scenario"), {}, tr("Scenario (*.json)"));
    if (!p.isEmpty())
      if (QString e = load_scenario_file(p); !e.isEmpty()) error(tr("Open scenario"), e);
  });
  file->addAction(tr("Open session..."), QKeySequence::Open, this, [this] {
    const QString p =
        QFileDialog::getOpenFileName(this, tr("Open session"), {}, tr("Session (*.smcsession *.json)"));
    if (!p.isEmpty())
      if (QString e = open_session(p); !e.isEmpty()) error(tr("Open session"), e);
  });
  recent_menu_ = file->addMenu(tr("Recent sessions"));
  file->addAction(tr("Open recording..."), this, [this] {
    const QString p =
        QFileDialog::getOpenFileName(this, tr("Open recording"), TargetPanel::open_recording_dir(),
                                     tr("Hardware recording (*.csv);;All files (*)"));
    if (!p.isEmpty())
      if (QString e = open_recording(p); !e.isEmpty()) error(tr("Open recording"), e);
  });
  file->addAction(tr("Save session..."), QKeySequence::Save, this, [this] {
    const QString p =
        QFileDialog::getSaveFileName(this, tr("Save session"), {}, tr("Session (*.smcsession)"));
    if (!p.isEmpty())
      if (QString e = save_session(p, session_data_->isChecked()); !e.isEmpty()) error(tr("Save session"), e);
  });
  file->addAction(session_data_);
  file->addAction(tr("Save scenario..."), this, [this] {
    const QString p = QFileDialog::getSaveFileName(this, tr("Save scenario"), {}, tr("Scenario (*.json)"));
    if (!p.isEmpty())
      if (QString e = save_scenario_file(p); !e.isEmpty()) error(tr("Save scenario"), e);
  });
  file->addSeparator();
  file->addAction(tr("Import reference CSV..."), this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, tr("Import reference table"), {},
                                                   tr("Reference table (*.csv *.txt);;All files (*)"));
    if (!p.isEmpty())
      if (QString e = import_reference_csv(p); !e.isEmpty()) error(tr("Import reference CSV"), e);
  });
  file->addSeparator();
  auto exp = [this](const QString& title, const QString& filter, auto fn) {
    return [this, title, filter, fn] {
      const int id = selected_run();
      if (id < 0) return error(title, tr("No run to export"));
      const QString p = QFileDialog::getSaveFileName(this, title, {}, filter);
      if (!p.isEmpty())
        if (QString e = (this->*fn)(id, p); !e.isEmpty()) error(title, e);
    };
  };
  file->addAction(tr("Export run as CSV..."), this,
                  exp(tr("Export CSV"), tr("CSV (*.csv)"), &MainWindow::export_csv));
  file->addAction(tr("Export run as MAT..."), this,
                  exp(tr("Export MAT"), tr("MATLAB (*.mat)"), &MainWindow::export_mat));
  file->addAction(visible_range_);
  file->addAction(tr("Export plot (PNG, PDF, SVG)..."), this, [this] {
    const QString p =
        QFileDialog::getSaveFileName(this, tr("Export plot"), {}, tr("Image (*.png *.pdf *.svg)"));
    if (!p.isEmpty())
      if (QString e = export_plot(p); !e.isEmpty()) error(tr("Export plot"), e);
  });
  file->addAction(tr("Copy plot image"), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_C), this, [this] {
    if (auto* p = plots_->current_plot()) QApplication::clipboard()->setPixmap(p->toPixmap());
  });
  file->addSeparator();
  file->addAction(tr("Quit"), QKeySequence::Quit, this, &QWidget::close);
  presets_menu_ = menuBar()->addMenu(tr("&Presets"));
  presets_menu_->setObjectName("presetsMenu");
  presets_menu_->setToolTipsVisible(true);
  connect(presets_menu_, &QMenu::aboutToShow, this, &MainWindow::rebuild_presets_menu);
  rebuild_presets_menu();
  auto* run = menuBar()->addMenu(tr("&Run"));
  run->addActions({run_, stop_, pause_, run_all_, auto_rerun_, clear_});
  auto* target = menuBar()->addMenu(tr("&Target"));
  target->setObjectName("targetMenu");
  target->addAction(target_action_);
  target->addSeparator();
  target->addAction(tr("Connect"), target_, &TargetPanel::connect_target);
  target->addAction(tr("Disconnect"), target_, &TargetPanel::disconnect_target);
  target->addAction(tr("Apply gains to target"), target_, &TargetPanel::apply_gains);
  target->addAction(tr("Start hardware run"), target_, &TargetPanel::start_hardware_run);
  target->addAction(tr("Stop hardware run"), target_, &TargetPanel::stop_hardware_run);
  auto* view = menuBar()->addMenu(tr("&View"));
  view->addActions({freeze_, autoscale_});
  view->addAction(tr("Copy metrics"), this, [this] { metrics_->copy(); });
  for (auto* d : findChildren<QDockWidget*>()) view->addAction(d->toggleViewAction());
}

void MainWindow::closeEvent(QCloseEvent* e) {
  sims_->worker().stop();
  save_settings();
  e->accept();
}

void MainWindow::dragEnterEvent(QDragEnterEvent* e) {
  for (const QUrl& u : e->mimeData()->urls())
    if (u.isLocalFile() && u.toLocalFile().endsWith(QLatin1String(".csv"), Qt::CaseInsensitive)) {
      e->acceptProposedAction();
      return;
    }
}

void MainWindow::dropEvent(QDropEvent* e) {
  for (const QUrl& u : e->mimeData()->urls())
    if (u.isLocalFile() && u.toLocalFile().endsWith(QLatin1String(".csv"), Qt::CaseInsensitive))
      if (QString err = open_recording(u.toLocalFile()); !err.isEmpty()) error(tr("Open recording"), err);
  e->acceptProposedAction();
}

void MainWindow::save_settings() {
  if (!use_settings_) return;
  QSettings st;
  st.setValue("window/geometry", saveGeometry());
  st.setValue("window/state", saveState());
  st.setValue("recent", recent_);
  st.setValue("pacing", pacing_->currentIndex());
  st.setValue("auto_rerun", auto_rerun_->isChecked());
  st.setValue("session_with_data", session_data_->isChecked());
}

void MainWindow::add_recent(const QString& path) {
  recent_.removeAll(path);
  recent_.prepend(path);
  while (recent_.size() > 8) recent_.removeLast();
  rebuild_recent_menu();
  save_settings();
}

void MainWindow::rebuild_recent_menu() {
  recent_menu_->clear();
  for (const QString& p : recent_)
    recent_menu_->addAction(p, this, [this, p] {
      if (QString e = open_session(p); !e.isEmpty()) error(tr("Open session"), e);
    });
  recent_menu_->setEnabled(!recent_.isEmpty());
}

void MainWindow::rebuild_presets_menu() {
  presets_menu_->clear();
  const auto presets = list_presets();
  for (const auto& p : presets) {
    QAction* a = presets_menu_->addAction(p.name);
    a->setObjectName("preset:" + p.name);
    a->setData(p.path);
    a->setToolTip(p.description.isEmpty() ? p.path : p.description);
    a->setStatusTip(p.description);
    const QString path = p.path, name = p.name;
    connect(a, &QAction::triggered, this, [this, path, name] {
      if (QString e = load_scenario_file(path); !e.isEmpty()) return error(tr("Preset %1").arg(name), e);
      statusBar()->showMessage(tr("Preset %1 loaded").arg(name), 5000);
    });
  }
  if (presets.empty()) {
    QAction* none = presets_menu_->addAction(tr("(no scenario files found)"));
    none->setEnabled(false);
    none->setToolTip(preset_search_dirs().join('\n'));
  }
}

void MainWindow::error(const QString& title, const QString& message) {
  last_error_ = message;
  statusBar()->showMessage(message, 10000);
  if (!quiet_) QMessageBox::warning(this, title, message);
}

void MainWindow::set_pacing(Pacing p) {
  pacing_->setCurrentIndex(static_cast<int>(p));
}
Pacing MainWindow::pacing() const {
  return static_cast<Pacing>(pacing_->currentIndex());
}

void MainWindow::update_actions() {
  run_->setEnabled(panel_->valid());
  run_->setToolTip(panel_->valid() ? tr("Run the scenario (F5)") : panel_->errors().join('\n'));
  run_all_->setEnabled(panel_->valid());
  stop_->setEnabled(sims_->running() || sims_->queued());
  pause_->setEnabled(sims_->running());
}

void MainWindow::update_status() {
  if (const Run* hw = runs_.find(target_->hardware_run())) {
    const double t = hw->samples.empty() ? 0.0 : hw->samples.back().t_s - hw->samples.front().t_s;
    st_state_->setText(tr("hardware run"));
    st_sim_->setText(tr("target %1 s").arg(t, 0, 'f', 3));
    st_wall_->setText(tr("%1 samples").arg(hw->samples.size()));
    st_rtf_->setText(tr("%1 lost frames").arg(target_->counters().lost_frames));
    return;
  }
  const SimWorker& worker = sims_->worker();
  const bool on = worker.running();
  st_state_->setText(!on ? tr("idle") : worker.paused() ? tr("paused") : tr("running"));
  const double sim = on ? worker.sim_time_s() - sims_->t_begin_s() : 0.0;
  const Run* r = runs_.find(sims_->current());
  const double sim_s =
      on ? sim : (r && !r->samples.empty() ? r->samples.back().t_s - r->samples.front().t_s : 0.0);
  const double wall = worker.wall_time_s();
  st_sim_->setText(tr("simulated %1 s").arg(sim_s, 0, 'f', 3));
  st_wall_->setText(tr("wall %1 s").arg(wall, 0, 'f', 3));
  st_rtf_->setText(wall > 0 ? tr("real-time factor %1").arg(sim_s / wall, 0, 'f', 1) : QString());
}

}  // namespace smc::ui
