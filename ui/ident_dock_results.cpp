// The Identify dock's results: the plot of a test (live, then measured against the identified plant's
// replay, with the residual), the estimates with their standard errors and the notes, the diff of
// the editor's plant and drive against the identified scenario, Accept and "Tune on this model".
#include <qcustomplot.h>
#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QSignalBlocker>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "io/csv.h"
#include "model/scenario_keys.h"
#include "ui/ident_dock.h"
#include "ui/param_rows.h"
#include "ui/scenario_panel.h"

namespace smc::ui {

namespace {

const char* unit_of(std::string_view channel) {
  for (const auto& col : model::kSampleColumns)
    if (channel == col.name) return col.unit;
  return "";
}

const char* channel_unit(std::size_t c) {
  return unit_of(identify::kFitChannels[c]);
}

// The channel that shows a test's response: the voltage that drives the standstill tests' currents,
// the speed of those that turn the shaft.
int response_channel(const std::string& test) {
  const std::string_view want = test == "no_load" || test == "coast" ? "omega" : "v_dse";
  for (std::size_t c = 0; c < identify::kFitChannelCount; ++c)
    if (want == identify::kFitChannels[c]) return static_cast<int>(c);
  return 0;
}

QString number(double v, int digits = 6) {
  return QString::fromStdString(io::format_number(v, digits));
}

// As tall as its rows (the page around it scrolls, not the table).
void fit_height(QTableWidget* t) {
  int h = t->horizontalHeader()->height() + 2 * t->frameWidth();
  for (int r = 0; r < t->rowCount(); ++r) h += t->rowHeight(r);
  t->setFixedHeight(std::max(h, t->horizontalHeader()->height() + 2 * t->frameWidth() + 24));
}

QTableWidget* make_table(QWidget* parent, const QStringList& headers, const char* name) {
  auto* t = new QTableWidget(0, static_cast<int>(headers.size()), parent);
  t->setObjectName(name);
  t->setHorizontalHeaderLabels(headers);
  t->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  t->verticalHeader()->setVisible(false);
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  fit_height(t);
  return t;
}

QVector<double> to_vector(const std::vector<double>& v, std::size_t n) {
  return QVector<double>(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(std::min(n, v.size())));
}

}  // namespace

QWidget* IdentDock::build_results() {
  // The plot over the tables; the tables scroll.
  auto* split = new QSplitter(Qt::Vertical, this);
  auto* box = new QWidget(split);
  auto* v = new QVBoxLayout(box);
  v->setContentsMargins(0, 0, 0, 0);
  auto* pick = new QHBoxLayout;
  trace_test_ = new QComboBox(box);
  trace_test_->setObjectName("identTraceTest");
  trace_channel_ = new QComboBox(box);
  trace_channel_->setObjectName("identTraceChannel");
  for (std::size_t c = 0; c < identify::kFitChannelCount; ++c)
    trace_channel_->addItem(QString("%1 [%2]").arg(identify::kFitChannels[c], channel_unit(c)));
  pick->addWidget(new QLabel(tr("Test"), box));
  pick->addWidget(trace_test_, 1);
  pick->addWidget(new QLabel(tr("Channel"), box));
  pick->addWidget(trace_channel_, 1);
  v->addLayout(pick);

  plot_ = new QCustomPlot(box);
  plot_->setObjectName("identPlot");
  plot_->setMinimumHeight(180);
  auto* residual_rect = new QCPAxisRect(plot_);
  plot_->plotLayout()->addElement(1, 0, residual_rect);
  plot_->plotLayout()->setRowStretchFactor(1, 0.45);
  auto* group = new QCPMarginGroup(plot_);
  plot_->axisRect(0)->setMarginGroup(QCP::msLeft | QCP::msRight, group);
  residual_rect->setMarginGroup(QCP::msLeft | QCP::msRight, group);
  auto* measured = plot_->addGraph();
  measured->setName(tr("measured"));
  measured->setPen(QPen(QColor(0x1f, 0x77, 0xb4), 1.5));
  auto* simulated = plot_->addGraph();
  simulated->setName(tr("identified model"));
  simulated->setPen(QPen(QColor(0xd6, 0x27, 0x28), 1.2, Qt::DashLine));
  auto* residual =
      plot_->addGraph(residual_rect->axis(QCPAxis::atBottom), residual_rect->axis(QCPAxis::atLeft));
  residual->setName(tr("residual (model - measured)"));
  residual->setPen(QPen(QColor(0x2c, 0xa0, 0x2c), 1.0));
  residual_rect->axis(QCPAxis::atBottom)->setLabel(tr("t [s]"));
  residual_rect->axis(QCPAxis::atLeft)->setLabel(tr("residual"));
  // The legend in a row of its own above the panels: it never hides a trace.
  plot_->legend->setVisible(true);
  plot_->legend->setFont(QFont(font().family(), 7));
  plot_->legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
  plot_->legend->setBorderPen(Qt::NoPen);
  plot_->plotLayout()->insertRow(0);
  plot_->plotLayout()->addElement(0, 0, plot_->legend);
  plot_->plotLayout()->setRowStretchFactor(0, 0.001);
  for (auto* rect : {plot_->axisRect(0), residual_rect})
    rect->axis(QCPAxis::atLeft)->ticker()->setTickCount(4);
  v->addWidget(plot_, 1);
  residual_ = new QLabel(box);
  residual_->setObjectName("identResidual");
  v->addWidget(residual_);
  auto* tables_scroll = new QScrollArea(split);
  auto* tables = new QWidget(tables_scroll);
  v = new QVBoxLayout(tables);

  v->addWidget(new QLabel(tr("Estimates"), tables));
  estimates_ = make_table(
      tables, {tr("Parameter"), tr("Start"), tr("Estimate"), tr("Std. error"), tr("Unit")}, "identEstimates");
  v->addWidget(estimates_);
  notes_ = new QLabel(tables);
  notes_->setObjectName("identNotes");
  notes_->setWordWrap(true);
  notes_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  v->addWidget(notes_);

  v->addWidget(new QLabel(tr("Changes to the editor's scenario"), tables));
  diff_ = make_table(tables, {tr("Parameter"), tr("Editor"), tr("Identified")}, "identDiff");
  v->addWidget(diff_);
  auto* buttons = new QHBoxLayout;
  accept_ = new QPushButton(tr("Accept"), tables);
  accept_->setObjectName("identAccept");
  accept_->setToolTip(
      tr("Put the identified plant and drive estimates into the scenario editor (Edit > Undo "
         "takes them back)"));
  tune_ = new QPushButton(tr("Tune on this model"), tables);
  tune_->setObjectName("identTune");
  tune_->setToolTip(tr("Open the Tune dock with the identified scenario as the tuning's base"));
  upload_ = new QPushButton(tr("Upload estimates to the target"), tables);
  upload_->setObjectName("identUpload");
  upload_->setToolTip(
      tr("Write the identified drive estimates (drive.est_*, from which the target derives its "
         "current-loop gains and slip gain) to the connected target, each read back; all or nothing"));
  buttons->addWidget(accept_);
  buttons->addWidget(tune_);
  buttons->addWidget(upload_);
  v->addLayout(buttons);
  tables_scroll->setWidget(tables);
  tables_scroll->setWidgetResizable(true);
  split->addWidget(box);
  split->addWidget(tables_scroll);
  split->setStretchFactor(0, 3);
  split->setStretchFactor(1, 2);

  connect(trace_test_, &QComboBox::currentIndexChanged, this, [this](int k) {
    const auto& traces = runner_.traces();
    if (k >= 0 && static_cast<std::size_t>(k) < traces.size()) {
      const QSignalBlocker block(trace_channel_);
      trace_channel_->setCurrentIndex(response_channel(traces[static_cast<std::size_t>(k)].test));
    }
    refresh_plot();
  });
  connect(trace_channel_, &QComboBox::currentIndexChanged, this, &IdentDock::refresh_plot);
  connect(accept_, &QPushButton::clicked, this, [this] {
    const QString e = accept();
    set_message(e.isEmpty() ? tr("the identified plant and drive estimates are in the editor (Edit > Undo "
                                 "takes them back)")
                            : e,
                !e.isEmpty());
  });
  connect(tune_, &QPushButton::clicked, this, [this] {
    if (const QString e = tune_on_model(); !e.isEmpty()) set_message(e, true);
  });
  connect(upload_, &QPushButton::clicked, this, [this] {
    const QString e = upload_estimates();
    set_message(e.isEmpty() ? tr("uploading the estimates to the target...") : e, !e.isEmpty());
  });
  return split;
}

void IdentDock::show_trace(int test_index, const QString& channel) {
  trace_test_->setCurrentIndex(test_index);
  for (std::size_t c = 0; c < identify::kFitChannelCount; ++c)
    if (channel == identify::kFitChannels[c]) trace_channel_->setCurrentIndex(static_cast<int>(c));
  refresh_plot();
}

void IdentDock::refresh_plot() {
  const auto& traces = runner_.traces();
  const int k = trace_test_->currentIndex();
  const auto c = static_cast<std::size_t>(std::max(0, trace_channel_->currentIndex()));
  for (int g = 0; g < plot_->graphCount(); ++g) plot_->graph(g)->data()->clear();
  residual_->clear();
  if (k < 0 || static_cast<std::size_t>(k) >= traces.size())
    return plot_->replot(QCustomPlot::rpQueuedReplot);
  const auto& t = traces[static_cast<std::size_t>(k)];
  const std::size_t n = std::min(t.t_s.size(), t.measured[c].size());
  const QVector<double> time = to_vector(t.t_s, n);
  plot_->graph(0)->setData(time, to_vector(t.measured[c], n), true);
  const std::size_t m = std::min(n, t.simulated[c].size());
  if (m > 0) {
    QVector<double> res(static_cast<qsizetype>(m));
    for (std::size_t i = 0; i < m; ++i) res[static_cast<qsizetype>(i)] = t.simulated[c][i] - t.measured[c][i];
    plot_->graph(1)->setData(to_vector(t.t_s, m), to_vector(t.simulated[c], m), true);
    plot_->graph(2)->setData(to_vector(t.t_s, m), res, true);
  }
  plot_->axisRect(0)->axis(QCPAxis::atLeft)->setLabel(trace_channel_->currentText());
  plot_->axisRect(0)->axis(QCPAxis::atTop)->setLabel({});
  plot_->rescaleAxes();
  // One time axis for both panels.
  plot_->axisRect(1)->axis(QCPAxis::atBottom)->setRange(plot_->axisRect(0)->axis(QCPAxis::atBottom)->range());
  plot_->replot(QCustomPlot::rpQueuedReplot);

  // The residual RMS from the start plant and from the identified one: the shown channel's, and
  // every channel's in the tooltip.
  const auto& r = runner_.result();
  if (!r || static_cast<std::size_t>(k) >= r->runs.size()) return;
  QStringList parts;
  for (const auto& ch : r->runs[static_cast<std::size_t>(k)].channels) {
    if (ch.measured_rms <= 0) continue;
    const QString line = tr("RMS residual of %1: start %2 → identified %3 %4")
                             .arg(QString::fromStdString(ch.channel), number(ch.initial_rms, 3),
                                  number(ch.rms, 3), unit_of(ch.channel));
    parts << line;
    if (ch.channel == identify::kFitChannels[c]) residual_->setText(line);
  }
  residual_->setToolTip(parts.join('\n'));
}

void IdentDock::refresh_estimates() {
  estimates_->setRowCount(0);
  fit_height(estimates_);
  notes_->clear();
  const auto& r = runner_.result();
  if (!r) return;
  for (std::size_t k = 0; k < r->params.size(); ++k) {
    const auto& p = r->params[k];
    const int row = estimates_->rowCount();
    estimates_->insertRow(row);
    QString tip =
        tr("searched in [%1, %2] %3").arg(number(p.lower), number(p.upper), QString::fromStdString(p.unit));
    // Its correlations with the others (the standard errors are lower bounds: see identify.h).
    for (std::size_t l = 0; l < r->params.size(); ++l)
      if (l != k && k < r->correlation.size() && l < r->correlation[k].size())
        tip += tr("\ncorrelation with %1: %2")
                   .arg(QString::fromStdString(r->params[l].key), number(r->correlation[k][l], 3));
    const QStringList cells = {QString::fromStdString(p.key), number(p.initial),
                               number(p.value) + (p.at_bound ? tr(" (at bound)") : QString()),
                               number(p.standard_error, 2), QString::fromStdString(p.unit)};
    for (int col = 0; col < cells.size(); ++col) {
      auto* item = new QTableWidgetItem(cells[col]);
      item->setToolTip(p.at_bound ? tr("on a bound: its standard error means little\n") + tip : tip);
      if (p.at_bound) item->setForeground(QColor(0xb0, 0, 0));
      estimates_->setItem(row, col, item);
    }
  }
  fit_height(estimates_);
  QStringList notes;
  for (const auto& n : r->notes) notes << QString::fromStdString(n);
  notes_->setText(tr("σ = %1 (1: residuals as the channel weights expect). ").arg(number(r->sigma, 3)) +
                  notes.join("; "));
}

std::optional<model::Scenario> IdentDock::identified() const {
  const auto& r = runner_.result();
  if (!r || runner_.running()) return std::nullopt;
  model::Scenario base = editor_->scenario();
  base.ident = control::IdentParams{};  // the scenario to use next is not a test
  return identify::identified_scenario(base, *r);
}

void IdentDock::refresh_diff() {
  diff_->setRowCount(0);
  fit_height(diff_);
  const auto next = identified();
  if (!next) return;
  const model::Scenario now = editor_->scenario();
  for (const auto& key : model::all_scenario_keys()) {
    if (key.group != model::ScenarioGroup::plant && key.group != model::ScenarioGroup::drive) continue;
    const double a = model::get_scenario_value(now, key), b = model::get_scenario_value(*next, key);
    if (a == b || (std::isnan(a) && std::isnan(b))) continue;
    const int row = diff_->rowCount();
    diff_->insertRow(row);
    const QStringList cells = {QString::fromStdString(key.path()), format_value(a), format_value(b)};
    for (int col = 0; col < cells.size(); ++col) {
      auto* item = new QTableWidgetItem(cells[col]);
      item->setToolTip(param_tooltip(*key.spec));
      diff_->setItem(row, col, item);
    }
  }
  fit_height(diff_);
}

QString IdentDock::accept() {
  const auto next = identified();
  if (!next) return tr("nothing identified yet");
  editor_->setScenario(*next);  // a committed edit: undoable in the window
  return editor_->valid() ? QString() : editor_->errors().join("; ");
}

QString IdentDock::upload_estimates() {
  const auto next = identified();
  if (!next) return tr("nothing identified yet");
  if (!uploader_ || !target_factory_) return tr("no target is connected (Target panel)");
  QString why;
  if (!uploader_(*next, why)) return tr("cannot upload the estimates: %1").arg(why);
  upload_->setEnabled(false);  // until the answer
  return {};
}

void IdentDock::estimates_uploaded(bool ok, const QString& message) {
  set_message(ok ? tr("estimates uploaded to the target: %1").arg(message)
                 : tr("the estimates were not uploaded: %1").arg(message),
              !ok);
  update_buttons();
}

QString IdentDock::tune_on_model() {
  const auto next = identified();
  if (!next) return tr("nothing identified yet");
  emit tuneOn(*next);
  return {};
}

}  // namespace smc::ui
