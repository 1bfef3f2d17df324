#include "ui/spectrum_view.h"

#include <qcustomplot.h>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "ui/result_table.h"
#include "ui/run_list_model.h"

namespace smc::ui {

std::vector<TraceDef> SpectrumView::traces() {
  std::vector<TraceDef> out;
  for (const auto& c : model::kSampleColumns) {
    if (c.field == &model::Sample::t_s) continue;
    TraceDef d{QStringLiteral("%1 [%2]").arg(QString::fromUtf8(c.name), QString::fromUtf8(c.unit)), c.field};
    if (c.field == &model::Sample::i_qse_ref_A)
      out.insert(out.begin(), d);
    else
      out.push_back(d);
  }
  return out;
}

SpectrumView::SpectrumView(const RunListModel& runs, QWidget* parent) : QWidget(parent), runs_(runs) {
  setObjectName("spectrumView");
  auto* lay = new QVBoxLayout(this);
  auto* row = new QHBoxLayout;
  trace_ = new QComboBox(this);
  trace_->setObjectName("spectrumTrace");
  for (const auto& t : traces()) trace_->addItem(t.label);
  window_ = new QComboBox(this);
  window_->setObjectName("spectrumWindow");
  for (const char* n : model::kWindowNames) window_->addItem(QString::fromUtf8(n));
  window_->setToolTip(tr("Amplitude-corrected window: a sinusoid reads its amplitude at its frequency"));
  scale_ = new QComboBox(this);
  scale_->setObjectName("spectrumScale");
  scale_->addItems({tr("amplitude"), tr("PSD")});
  scale_->setToolTip(
      tr("Amplitude [unit] (peak amplitude of a sinusoid) or power spectral density [unit^2/Hz]"));
  log_x_ = new QCheckBox(tr("log f"), this);
  log_x_->setObjectName("spectrumLogF");
  log_y_ = new QCheckBox(tr("log y"), this);
  log_y_->setObjectName("spectrumLogY");
  log_y_->setChecked(true);
  floor_ = new QDoubleSpinBox(this);
  floor_->setObjectName("spectrumFloor");
  floor_->setRange(0.0, 1e6);
  floor_->setDecimals(1);
  floor_->setSuffix(" Hz");
  floor_->setValue(model::kDefaultPeakMinHz);
  floor_->setKeyboardTracking(false);
  floor_->setToolTip(
      tr("The peak is searched at and above this frequency: above the reference's motion, "
         "so the peak of i*_qse is its chattering"));
  row->addWidget(trace_);
  row->addWidget(window_);
  row->addWidget(scale_);
  row->addWidget(log_x_);
  row->addWidget(log_y_);
  row->addWidget(new QLabel(tr("peak from"), this));
  row->addWidget(floor_);
  row->addStretch(1);
  lay->addLayout(row);
  auto* body = new QHBoxLayout;
  plot_ = new QCustomPlot(this);
  plot_->setObjectName("spectrumPlot");
  plot_->setInteractions(QCP::iRangeDrag | QCP::iRangeZoom);
  plot_->setMinimumHeight(100);
  plot_->xAxis->setLabel(tr("f [Hz]"));
  body->addWidget(plot_, 3);
  const ResultSide side = make_result_side(this, "spectrumPeaks", "spectrumNote", 3);
  table_ = side.table;
  note_ = side.note;
  body->addLayout(side.layout, 2);
  lay->addLayout(body, 1);

  debounce_.setSingleShot(true);
  debounce_.setInterval(150);
  connect(&debounce_, &QTimer::timeout, this, &SpectrumView::start);
  for (auto* c : {trace_, window_, scale_})
    connect(c, &QComboBox::currentIndexChanged, this, &SpectrumView::schedule);
  for (auto* c : {log_x_, log_y_}) connect(c, &QCheckBox::toggled, this, &SpectrumView::schedule);
  connect(floor_, &QDoubleSpinBox::valueChanged, this, &SpectrumView::schedule);
  apply_axes();
}

SpectrumView::~SpectrumView() = default;  // waits for at most one FFT of bounded length (kMaxSamples)

void SpectrumView::set_time_range(double t_lo_s, double t_hi_s) {
  if (t_lo_s == t_lo_ && t_hi_s == t_hi_) return;
  t_lo_ = t_lo_s;
  t_hi_ = t_hi_s;
  schedule();
}

void SpectrumView::set_display_units(const DisplayUnits& units) {
  units_ = units;
  const auto tr_list = traces();
  for (int k = 0; k < trace_->count(); ++k)
    trace_->setItemText(k, units_.label(tr_list[static_cast<std::size_t>(k)].label));
  schedule();
}

void SpectrumView::schedule() {
  debounce_.start();
}

bool SpectrumView::busy() const {
  return debounce_.isActive() || fft_.running() || again_;
}

void SpectrumView::showEvent(QShowEvent* e) {
  QWidget::showEvent(e);
  schedule();  // skipped while hidden
}

void SpectrumView::start() {
  if (!isVisible()) return;  // a hidden dock computes nothing; showEvent() schedules it
  if (fft_.running()) {
    again_ = true;
    return;
  }
  const auto all = traces();
  const TraceDef& def = all[static_cast<std::size_t>(std::max(0, trace_->currentIndex()))];
  const double k = units_.label_factor(def.label);
  std::vector<Input> in;
  for (const auto& r : runs_.runs()) {
    if (!r->visible || !r->complete) continue;
    const auto& s = r->samples;
    const auto lo = std::lower_bound(s.begin(), s.end(), t_lo_,
                                     [](const model::Sample& a, double t) { return a.t_s < t; });
    auto hi =
        std::upper_bound(lo, s.end(), t_hi_, [](double t, const model::Sample& a) { return t < a.t_s; });
    const bool truncated = static_cast<std::size_t>(hi - lo) > kMaxSamples;
    if (truncated) hi = lo + static_cast<std::ptrdiff_t>(kMaxSamples);
    Input x{r->id, r->name, r->colour, {}, {}, truncated};
    x.t.reserve(static_cast<std::size_t>(hi - lo));
    x.x.reserve(x.t.capacity());
    for (auto it = lo; it != hi; ++it) {
      x.t.push_back(it->t_s);
      x.x.push_back(k * ((*it).*def.field));
    }
    in.push_back(std::move(x));
  }
  const auto window = static_cast<model::Window>(std::max(0, window_->currentIndex()));
  const double floor_Hz = floor_->value();
  const double inf = std::numeric_limits<double>::infinity();
  auto work = [in = std::move(in), window, floor_Hz, inf](const auto&, const std::atomic<bool>&) {
    std::vector<Output> out;
    for (const auto& x : in)
      out.push_back(
          {x.id, x.name, x.colour, x.truncated, model::analyse_trace(x.t, x.x, -inf, inf, window, floor_Hz)});
    return out;
  };
  fft_.start(std::move(work), {}, [this](std::vector<Output> out) {
    show_results(out);
    if (again_) {
      again_ = false;
      start();
    }
  });
}

void SpectrumView::apply_axes() {
  const bool lx = log_x_->isChecked(), ly = log_y_->isChecked();
  plot_->xAxis->setScaleType(lx ? QCPAxis::stLogarithmic : QCPAxis::stLinear);
  plot_->xAxis->setTicker(lx ? QSharedPointer<QCPAxisTicker>(new QCPAxisTickerLog)
                             : QSharedPointer<QCPAxisTicker>(new QCPAxisTicker));
  plot_->yAxis->setScaleType(ly ? QCPAxis::stLogarithmic : QCPAxis::stLinear);
  plot_->yAxis->setTicker(ly ? QSharedPointer<QCPAxisTicker>(new QCPAxisTickerLog)
                             : QSharedPointer<QCPAxisTicker>(new QCPAxisTicker));
  const auto all = traces();
  const QString unit =
      units_.unit(label_unit(all[static_cast<std::size_t>(std::max(0, trace_->currentIndex()))].label));
  plot_->yAxis->setLabel(scale_->currentIndex() == 1 ? tr("PSD [%1^2/Hz]").arg(unit)
                                                     : tr("amplitude [%1]").arg(unit));
  table_->setHorizontalHeaderLabels({tr("Run"), tr("peak [Hz]"), tr("amplitude [%1]").arg(unit)});
}

void SpectrumView::show_results(const std::vector<Output>& out) {
  apply_axes();
  plot_->clearGraphs();
  peaks_.clear();
  const bool psd = scale_->currentIndex() == 1, lx = log_x_->isChecked(), ly = log_y_->isChecked();
  table_->setRowCount(0);
  QStringList notes;
  double y_max = 0;
  for (const auto& o : out) {
    const auto& s = o.result.spectrum;
    if (s.f_Hz.empty()) continue;
    const auto& y = psd ? s.psd : s.amplitude;
    for (double v : y) y_max = std::max(y_max, v);
  }
  const double y_floor = y_max > 0 ? y_max * 1e-9 : 1e-12;  // zeros on a log axis
  for (const auto& o : out) {
    const auto& s = o.result.spectrum;
    if (s.f_Hz.empty()) {
      notes << tr("%1: fewer than 8 samples in the range").arg(o.name);
      continue;
    }
    auto* g = plot_->addGraph();
    g->setPen(QPen(o.colour, 1.0));
    g->setName(o.name);
    const auto& y = psd ? s.psd : s.amplitude;
    QVector<double> xs, ys;
    xs.reserve(static_cast<qsizetype>(s.f_Hz.size()));
    ys.reserve(xs.capacity());
    for (std::size_t k = lx ? 1 : 0; k < s.f_Hz.size(); ++k) {
      xs.push_back(s.f_Hz[k]);
      ys.push_back(ly ? std::max(y[k], y_floor) : y[k]);
    }
    g->setData(xs, ys, true);
    const auto& p = o.result.peak;
    peaks_.push_back({o.id, o.name, p, s.resolution_Hz, s.n_samples});
    if (o.truncated) notes << tr("%1: the first %2 samples of the range").arg(o.name).arg(kMaxSamples);
    const int row = add_run_row(table_, o.name, o.colour,
                                tr("%1 samples at %2 Hz, resolution %3 Hz")
                                    .arg(s.n_samples)
                                    .arg(s.fs_Hz, 0, 'g', 6)
                                    .arg(s.resolution_Hz, 0, 'g', 4));
    table_->setItem(row, 1, new QTableWidgetItem(p.found ? QString::number(p.f_Hz, 'g', 5) : tr("none")));
    table_->setItem(row, 2, new QTableWidgetItem(p.found ? QString::number(p.amplitude, 'g', 4) : QString()));
    if (p.found) {
      auto* m = plot_->addGraph();  // the peak's marker, on the amplitude it reads
      m->setLineStyle(QCPGraph::lsNone);
      m->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssCircle, o.colour, 7));
      const std::size_t bin =
          static_cast<std::size_t>(std::lround(p.f_Hz / s.fs_Hz * static_cast<double>(s.n_fft)));
      const double at = psd ? s.psd[std::min(bin, s.psd.size() - 1)] : p.amplitude;
      m->addData(p.f_Hz, ly ? std::max(at, y_floor) : at);
    }
  }
  table_->resizeColumnsToContents();
  note_->setText(notes.join('\n'));
  plot_->rescaleAxes();
  plot_->replot(QCustomPlot::rpQueuedReplot);
  emit updated();
}

}  // namespace smc::ui
