// MainWindow: the analysis around the plots - the Spectrum dock (ui/spectrum_view.h) fed with the runs
// and the visible time range; the Frequency response dock (ui/freq_response_view.h), whose Run
// simulates the editor's scenario with its excitation as any run; View > Units (deg, rpm) pushed to every
// view that shows a value; and the Help menu: keyboard shortcuts, About, and what eq. 8's verdict means.
// Dialogs are non-modal (show(), no nested event loop).
#include <QAction>
#include <QDialog>
#include <QDockWidget>
#include <QHeaderView>
#include <QLabel>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QScrollArea>
#include <QSettings>
#include <QTableWidget>
#include <QVBoxLayout>
#include <QWhatsThis>
#include <algorithm>

#include "ui/cursors.h"
#include "ui/freq_response_view.h"
#include "ui/main_window.h"
#include "ui/metrics_table.h"
#include "ui/plot_panels.h"
#include "ui/scenario_panel.h"
#include "ui/spectrum_view.h"

namespace smc::ui {

namespace {

QString compiler() {
#if defined(__clang__)
  return QStringLiteral("clang %1").arg(QString::fromLatin1(__clang_version__));
#elif defined(__GNUC__)
  return QStringLiteral("gcc %1").arg(QString::fromLatin1(__VERSION__));
#else
  return QStringLiteral("unknown compiler");
#endif
}

// A non-modal box that deletes itself when closed.
void show_box(QWidget* parent, const QString& title, const QString& text, const QString& name) {
  auto* box = new QMessageBox(QMessageBox::Information, title, text, QMessageBox::Close, parent);
  box->setObjectName(name);
  box->setTextFormat(Qt::RichText);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->setModal(false);
  box->show();
}

}  // namespace

QString MainWindow::eq8_explanation() {
  return tr(
      "<b>Eq. 8: the super-twisting gain condition</b><p>Eq. 8 of the paper is a <i>sufficient</i> "
      "condition on W and &lambda; for the super-twisting controller (HOSM) to drive s to 0 in finite time, "
      "for any disturbance within worst-case bounds &Phi; (the rate of the disturbance) and "
      "&Gamma;<sub>m</sub>, "
      "&Gamma;<sub>M</sub> (the control gain), which the workbench estimates from the model.</p>"
      "<p><b>\"holds\"</b>: convergence is guaranteed for disturbances within those bounds.<br>"
      "<b>\"fails\"</b>: no guarantee - <i>not</i> a fault. The bounds are worst cases (a friction reversal "
      "gives a large &Phi;), so a run may still track well; the paper's own gains fail it. Look at the "
      "plots.<br><b>&lambda;<sub>min</sub> = &infin;</b>: no &lambda; satisfies eq. 8 while W &le; &Phi;; "
      "W must exceed &Phi; first, then a finite &lambda;<sub>min</sub> appears.</p>"
      "<p><code>smc-sim check-gains</code> prints the same check on the command line.</p>");
}

QStringList MainWindow::shortcut_list() const {
  QStringList rows;
  for (const QAction* a : findChildren<QAction*>()) {
    if (a->shortcuts().isEmpty()) continue;
    QStringList keys;
    for (const auto& k : a->shortcuts()) keys << k.toString(QKeySequence::NativeText);
    QString text = a->text();
    text.remove(u'&');
    rows << QStringLiteral("%1\t%2").arg(keys.join(QStringLiteral(", ")), text);
  }
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  // The plots' mouse gestures: not actions, so listed here.
  rows << tr("Ctrl+click\tplace cursor A") << tr("Shift+click\tplace cursor B")
       << tr("Wheel\tzoom the plot (an axis alone when selected)") << tr("Drag\tpan the plot")
       << tr("Right-click\tthe plot's menu: legends, autoscale, copy image");
  return rows;
}

QString MainWindow::about_text() const {
  return tr("<b>SMC Workbench %1</b><p>Robust position and speed control of a vector-controlled induction "
            "machine (Goh, Dunnigan and Williams, PEMD 2004).</p>"
            "<p>Qt %2 (built with %3)<br>Build: %4, %5</p>")
      .arg(QStringLiteral(SMC_VERSION), QString::fromLatin1(qVersion()), QStringLiteral(QT_VERSION_STR),
           QStringLiteral(SMC_BUILD_TYPE).isEmpty() ? tr("no build type") : QStringLiteral(SMC_BUILD_TYPE),
           compiler());
}

void MainWindow::set_display_units(const DisplayUnits& units) {
  units_ = units;
  {
    const QSignalBlocker b1(degrees_), b2(rpm_);
    degrees_->setChecked(units.degrees);
    rpm_->setChecked(units.rpm);
  }
  plots_->set_display_units(units);
  cursors_->set_display_units(units);
  metrics_->set_display_units(units);
  metrics_->refresh(runs_);
  spectrum_->set_display_units(units);
  if (use_settings_) {
    QSettings st;
    st.setValue("units/degrees", units.degrees);
    st.setValue("units/rpm", units.rpm);
  }
}

void MainWindow::build_analysis() {
  // The Spectrum dock, below the plots beside the metrics.
  auto* sd = new QDockWidget(tr("Spectrum"), this);
  sd->setObjectName("spectrumDock");
  spectrum_ = new SpectrumView(runs_, sd);
  // In a scroll area: the dock shares the bottom area with the metrics and must not make it taller
  // (the plots above keep their height).
  auto* scroll = new QScrollArea(sd);
  scroll->setWidget(spectrum_);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  sd->setWidget(scroll);
  addDockWidget(Qt::BottomDockWidgetArea, sd);
  if (auto* md = findChild<QDockWidget*>("metricsDock")) tabifyDockWidget(md, sd);
  if (auto* md = findChild<QDockWidget*>("metricsDock")) md->raise();
  connect(plots_->main_figure(), &StackedPlot::xRangeChanged, spectrum_,
          [this](const QCPRange& r) { spectrum_->set_time_range(r.lower, r.upper); });
  connect(&runs_, &RunListModel::runChanged, spectrum_, &SpectrumView::schedule);  // also on completion
  connect(&runs_, &RunListModel::runAdded, spectrum_, &SpectrumView::schedule);    // recordings, sessions
  connect(&runs_, &RunListModel::rowsRemoved, spectrum_, &SpectrumView::schedule);
  const auto x = plots_->main_figure()->x_range();
  spectrum_->set_time_range(x.lower, x.upper);

  // The Frequency response dock, tabbed with the two above.
  auto* fd = new QDockWidget(tr("Frequency response"), this);
  fd->setObjectName("freqResponseDock");
  freq_ = new FreqResponseView(runs_, fd);
  auto* fscroll = new QScrollArea(fd);
  fscroll->setWidget(freq_);
  fscroll->setWidgetResizable(true);
  fscroll->setFrameShape(QFrame::NoFrame);
  fd->setWidget(fscroll);
  addDockWidget(Qt::BottomDockWidgetArea, fd);
  tabifyDockWidget(sd, fd);
  if (auto* md = findChild<QDockWidget*>("metricsDock")) md->raise();
  connect(&runs_, &RunListModel::runChanged, freq_, &FreqResponseView::schedule);
  connect(&runs_, &RunListModel::runAdded, freq_, &FreqResponseView::schedule);
  connect(&runs_, &RunListModel::rowsRemoved, freq_, &FreqResponseView::schedule);
  connect(freq_, &FreqResponseView::runRequested, this, [this](const control::ExciteParams& e) {
    if (!panel_->valid())
      return error(tr("Frequency response"), tr("The scenario is invalid: fix it first."));
    model::Scenario s = panel_->scenario();
    s.excite = e;
    // Long enough for the whole excitation (and a little after it).
    s.sim.duration_s = std::max(s.sim.duration_s, static_cast<double>(e.start_s + e.sweep_s) + 0.05);
    if (const auto errs = model::validate_scenario(s); !errs.empty())
      return error(tr("Frequency response"), QString::fromStdString(errs.front()));
    start(s, false,
          QStringLiteral("FR %1 %2")
              .arg(QString::fromUtf8(control::kExciteLoopNameList[static_cast<int>(control::excite_loop(e))]),
                   QString::fromUtf8(
                       control::kExciteSignalNameList[static_cast<int>(control::excite_signal(e))])));
  });

  QMenu* view = nullptr;
  for (QAction* a : menuBar()->actions())
    if (a->menu() && a->text() == tr("&View")) view = a->menu();
  if (!view) view = menuBar()->addMenu(tr("&View"));
  view->addAction(sd->toggleViewAction());
  view->addAction(fd->toggleViewAction());
  QMenu* units = view->addMenu(tr("Units"));
  units->setObjectName("unitsMenu");
  degrees_ = units->addAction(tr("Angles in degrees"));
  degrees_->setObjectName("unitsDegrees");
  degrees_->setCheckable(true);
  degrees_->setToolTip(
      tr("Show angles in deg instead of rad (plots, cursors, metrics, spectrum, CSV export)"));
  rpm_ = units->addAction(tr("Speeds in rpm"));
  rpm_->setObjectName("unitsRpm");
  rpm_->setCheckable(true);
  rpm_->setToolTip(tr("Show speeds in rpm instead of rad/s (plots, cursors, metrics, spectrum, CSV export)"));
  const auto toggled = [this] { set_display_units({degrees_->isChecked(), rpm_->isChecked()}); };
  connect(degrees_, &QAction::toggled, this, toggled);
  connect(rpm_, &QAction::toggled, this, toggled);
  if (use_settings_) {
    QSettings st;
    const DisplayUnits saved{st.value("units/degrees", false).toBool(),
                             st.value("units/rpm", false).toBool()};
    if (saved != DisplayUnits{}) set_display_units(saved);
  }

  // Help.
  panel_->gainConditionLabel()->setWhatsThis(eq8_explanation());
  panel_->gainConditionHelp()->setWhatsThis(eq8_explanation());
  help_menu_ = menuBar()->addMenu(tr("&Help"));
  help_menu_->setObjectName("helpMenu");
  QAction* keys = help_menu_->addAction(tr("Keyboard shortcuts"));
  keys->setObjectName("helpShortcuts");
  connect(keys, &QAction::triggered, this, [this] {
    auto* d = new QDialog(this);
    d->setObjectName("shortcutsDialog");
    d->setWindowTitle(tr("Keyboard shortcuts"));
    d->setAttribute(Qt::WA_DeleteOnClose);
    auto* lay = new QVBoxLayout(d);
    const QStringList rows = shortcut_list();
    auto* t = new QTableWidget(static_cast<int>(rows.size()), 2, d);
    t->setHorizontalHeaderLabels({tr("Keys"), tr("Action")});
    t->verticalHeader()->hide();
    t->setEditTriggers(QAbstractItemView::NoEditTriggers);
    for (int r = 0; r < rows.size(); ++r) {
      const QStringList cells = rows[r].split(u'\t');
      for (int c = 0; c < 2; ++c) t->setItem(r, c, new QTableWidgetItem(cells.value(c)));
    }
    t->resizeColumnsToContents();
    t->horizontalHeader()->setStretchLastSection(true);
    lay->addWidget(t);
    d->resize(480, 420);
    d->show();
  });
  QAction* eq8 = help_menu_->addAction(tr("What is eq. 8?"));
  eq8->setObjectName("helpEq8");
  connect(eq8, &QAction::triggered, this,
          [this] { show_box(this, tr("What is eq. 8?"), eq8_explanation(), QStringLiteral("eq8Box")); });
  help_menu_->addAction(QWhatsThis::createAction(this));
  help_menu_->addSeparator();
  QAction* about = help_menu_->addAction(tr("About SMC Workbench"));
  about->setObjectName("helpAbout");
  connect(about, &QAction::triggered, this,
          [this] { show_box(this, tr("About SMC Workbench"), about_text(), QStringLiteral("aboutBox")); });
}

}  // namespace smc::ui
