#include "ui/freq_response_view.h"

#include <qcustomplot.h>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>

#include "ui/result_table.h"
#include "ui/run_list_model.h"

namespace smc::ui {
namespace {

QDoubleSpinBox* spin(QWidget* parent, const char* name, double lo, double hi, double value,
                     const QString& suffix, const QString& tip) {
  auto* s = new QDoubleSpinBox(parent);
  s->setObjectName(name);
  s->setRange(lo, hi);
  s->setDecimals(2);
  s->setValue(value);
  s->setSuffix(suffix);
  s->setKeyboardTracking(false);
  s->setToolTip(tip);
  return s;
}

// The table row's range, for the spin boxes (one definition of each parameter: excite_param_table).
const control::ParamSpec& row(const char* key) {
  for (const auto& r : control::excite_param_table())
    if (std::string_view(r.spec.key) == key) return r.spec;
  return control::excite_param_table()[0].spec;
}

QCustomPlot* bode_axes(QWidget* parent, const char* name, const QString& y_label) {
  auto* p = new QCustomPlot(parent);
  p->setObjectName(name);
  p->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  p->setMinimumHeight(90);
  p->xAxis->setScaleType(QCPAxis::stLogarithmic);
  p->xAxis->setTicker(QSharedPointer<QCPAxisTicker>(new QCPAxisTickerLog));
  p->xAxis->setLabel(QObject::tr("f [Hz]"));
  p->yAxis->setLabel(y_label);
  return p;
}

QString crossing_text(const model::Crossing& c, const char* unit) {
  if (!c.found) return QObject::tr("not found");
  return QStringLiteral("%1 %2 at %3 Hz")
      .arg(c.value, 0, 'g', 3)
      .arg(QString::fromUtf8(unit))
      .arg(c.f_Hz, 0, 'g', 4);
}

}  // namespace

FreqResponseView::FreqResponseView(const RunListModel& runs, QWidget* parent) : QWidget(parent), runs_(runs) {
  setObjectName("freqResponseView");
  auto* lay = new QVBoxLayout(this);
  auto* top = new QHBoxLayout;
  loop_ = new QComboBox(this);
  loop_->setObjectName("freqLoop");
  for (const char* n : control::kExciteLoopNameList) loop_->addItem(QString::fromUtf8(n));
  loop_->setToolTip(tr("current: i_qse / i*_qse; speed: the loop broken at i*_qse, L = -u / i*_qse"));
  signal_ = new QComboBox(this);
  signal_->setObjectName("freqSignal");
  signal_->addItems({QStringLiteral("chirp"), QStringLiteral("prbs")});
  signal_->setToolTip(QString::fromUtf8(row("signal").help));
  const auto& a = row("amplitude_A");
  amplitude_ = spin(this, "freqAmplitude", 0.01, a.max_value, a.default_value, QStringLiteral(" A"),
                    QString::fromUtf8(a.help));
  const auto& f0 = row("f0_Hz");
  f0_ = spin(this, "freqF0", 0.01, 2500, f0.default_value, QStringLiteral(" Hz"), QString::fromUtf8(f0.help));
  const auto& f1 = row("f1_Hz");
  f1_ = spin(this, "freqF1", 0.01, 2500, f1.default_value, QStringLiteral(" Hz"), QString::fromUtf8(f1.help));
  show_ = new QComboBox(this);
  show_->setObjectName("freqShow");
  show_->addItems({tr("closed loop T"), tr("loop gain L")});
  run_ = new QPushButton(tr("Run"), this);
  run_->setObjectName("freqRun");
  run_->setToolTip(tr("Simulate the editor's scenario with this excitation (a new run in the run list)"));
  top->addWidget(loop_);
  top->addWidget(signal_);
  top->addWidget(amplitude_);
  top->addWidget(f0_);
  top->addWidget(f1_);
  top->addWidget(show_);
  top->addWidget(run_);
  top->addStretch(1);
  lay->addLayout(top);
  auto* body = new QHBoxLayout;
  auto* plots = new QVBoxLayout;
  gain_ = bode_axes(this, "freqGainPlot", tr("gain [dB]"));
  phase_ = bode_axes(this, "freqPhasePlot", tr("phase [deg]"));
  plots->addWidget(gain_, 1);
  plots->addWidget(phase_, 1);
  body->addLayout(plots, 3);
  const ResultSide side = make_result_side(this, "freqTable", "freqNote", 4);
  table_ = side.table;
  note_ = side.note;
  table_->setHorizontalHeaderLabels({tr("Run"), tr("bandwidth"), tr("gain margin"), tr("phase margin")});
  body->addLayout(side.layout, 2);
  lay->addLayout(body, 1);

  debounce_.setSingleShot(true);
  debounce_.setInterval(150);
  connect(&debounce_, &QTimer::timeout, this, &FreqResponseView::start);
  for (auto* c : {loop_, signal_, show_})
    connect(c, &QComboBox::currentIndexChanged, this, &FreqResponseView::schedule);
  for (auto* s : {amplitude_, f0_, f1_})
    connect(s, &QDoubleSpinBox::valueChanged, this, &FreqResponseView::schedule);
  connect(run_, &QPushButton::clicked, this, [this] { emit runRequested(excitation()); });
}

FreqResponseView::~FreqResponseView() = default;  // worker_ stops between runs and joins

control::ExciteParams FreqResponseView::excitation() const {
  control::ExciteParams p;
  p.signal = static_cast<control::real_t>(signal_->currentIndex() == 1 ? control::ExciteSignal::prbs
                                                                       : control::ExciteSignal::chirp);
  p.loop = static_cast<control::real_t>(loop());
  p.amplitude_A = static_cast<control::real_t>(amplitude_->value());
  p.f0_Hz = static_cast<control::real_t>(f0_->value());
  p.f1_Hz = static_cast<control::real_t>(f1_->value());
  return p;
}

control::ExciteLoop FreqResponseView::loop() const {
  return loop_->currentIndex() == 1 ? control::ExciteLoop::speed : control::ExciteLoop::current;
}

void FreqResponseView::schedule() {
  debounce_.start();
}

bool FreqResponseView::busy() const {
  return debounce_.isActive() || worker_.running() || again_;
}

void FreqResponseView::showEvent(QShowEvent* e) {
  QWidget::showEvent(e);
  schedule();
}

void FreqResponseView::start() {
  if (!isVisible()) return;
  if (worker_.running()) {
    again_ = true;
    return;
  }
  std::vector<Input> in;
  const control::ExciteParams mine = excitation();
  for (const auto& r : runs_.runs()) {
    if (!r->visible || !r->complete) continue;
    const bool own = control::excite_signal(r->scenario.excite) != control::ExciteSignal::off;
    if (!own && !r->hardware) continue;  // a simulation without an excitation: nothing to measure
    in.push_back({r->id, r->name, r->colour, r->samples, own ? r->scenario.excite : mine,
                  model::position_period_s(r->scenario)});
  }
  const control::ExciteLoop loop = this->loop();
  auto work = [in = std::move(in), loop](const auto&, const std::atomic<bool>& stop) {
    std::vector<Output> out;
    for (const auto& x : in) {
      if (stop) break;  // the dock is closing: its destructor waits for at most one run's analysis
      out.push_back(
          {x.id, x.name, x.colour, model::analyse_samples(loop, x.samples, x.excite, x.T_pos_s, {})});
    }
    return out;
  };
  worker_.start(std::move(work), {}, [this](std::vector<Output> out) {
    show_results(out);
    if (again_) {
      again_ = false;
      start();
    }
  });
}

void FreqResponseView::show_results(const std::vector<Output>& out) {
  const bool show_L = show_->currentIndex() == 1;
  gain_->clearGraphs();
  phase_->clearGraphs();
  results_.clear();
  table_->setRowCount(0);
  QStringList notes;
  for (const auto& o : out) {
    const auto& r = o.response;
    if (!r.error.empty()) {
      notes << QStringLiteral("%1: %2").arg(o.name, QString::fromStdString(r.error));
      continue;
    }
    results_.push_back({o.id, o.name, r});
    auto* g = gain_->addGraph();
    auto* p = phase_->addGraph();
    g->setPen(QPen(o.colour, 1.2));
    p->setPen(QPen(o.colour, 1.2));
    g->setName(o.name);
    QVector<double> f, gd, pd;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t k = 0; k < r.f_Hz.size(); ++k) {
      const auto z = show_L ? r.L[k] : r.T[k];
      f.push_back(r.f_Hz[k]);
      gd.push_back(r.coherent[k] ? model::gain_dB(z) : nan);  // a gap where the point is not coherent
      pd.push_back(r.coherent[k] ? model::phase_deg(z) : nan);
    }
    g->setData(f, gd, true);
    p->setData(f, pd, true);
    const int row =
        add_run_row(table_, o.name, o.colour, QString::fromStdString(model::freq_response_summary(r)));
    table_->setItem(
        row, 1,
        new QTableWidgetItem(r.bandwidth.found ? QStringLiteral("%1 Hz").arg(r.bandwidth.f_Hz, 0, 'g', 4)
                                               : tr("not found")));
    table_->setItem(row, 2, new QTableWidgetItem(crossing_text(r.gain_margin, "dB")));
    table_->setItem(row, 3, new QTableWidgetItem(crossing_text(r.phase_margin, "deg")));
  }
  if (out.empty())
    notes << tr("No run with an excitation: press Run, or open a recording of an excited hardware run.");
  table_->resizeColumnsToContents();
  note_->setText(notes.join('\n'));
  for (auto* plot : {gain_, phase_}) {
    plot->rescaleAxes();
    plot->replot(QCustomPlot::rpQueuedReplot);
  }
  emit updated();
}

}  // namespace smc::ui
