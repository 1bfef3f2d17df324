#pragma once
// The Spectrum dock: the amplitude spectrum (or PSD) of one trace of every visible, finished run over
// the plots' visible time range, overlaid in the runs' colours, and each run's dominant peak above a
// floor - the chattering frequency and amplitude of i*_qse by default - in a table and as a marker.
//
// Inputs: the run list, the time range (the main figure's x axis), the display units; the choices of
// the dock: the trace (any sample column, model::kSampleColumns), the window (model::kWindowNames),
// amplitude [unit] or PSD [unit^2/Hz], log frequency and log magnitude axes, the peak floor [Hz].
// Output: the plot, the peak table, peaks() (what the table shows) and the signal updated().
// The computation is model::analyse_trace, as `smc-sim spectrum`; it runs on a worker thread
// on copies of the samples, debounced, so the UI thread never waits for an FFT; at most
// kMaxSamples samples of a run are analysed (the first of the range; the table says so).
#include <QTimer>
#include <QWidget>
#include <limits>
#include <variant>
#include <vector>

#include "model/spectrum.h"
#include "ui/display_units.h"
#include "ui/stacked_plot.h"
#include "ui/worker_handoff.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QTableWidget;
class QCustomPlot;

namespace smc::ui {

class RunListModel;

class SpectrumView : public QWidget {
  Q_OBJECT
 public:
  static constexpr std::size_t kMaxSamples = std::size_t{1} << 21;
  explicit SpectrumView(const RunListModel& runs, QWidget* parent = nullptr);
  ~SpectrumView() override;  ///< waits for a computation in progress

  /// The traces offered: every sample column but t; i*_qse first.
  static std::vector<TraceDef> traces();
  void set_time_range(double t_lo_s, double t_hi_s);
  void set_display_units(const DisplayUnits& units);
  /// A recomputation after the debounce (runs or choices changed).
  void schedule();
  /// Scheduled or computing: peaks() is not yet up to date.
  bool busy() const;

  struct RunPeak {
    int id;
    QString run;
    model::SpectralPeak peak;  ///< amplitude in the display unit of the trace
    double resolution_Hz;
    std::size_t samples;
  };
  const std::vector<RunPeak>& peaks() const { return peaks_; }
  /// Small: the dock shares the bottom area with the metrics, and the plots above keep their height.
  QSize sizeHint() const override { return {480, 120}; }
  QCustomPlot* plot() const { return plot_; }
  QComboBox* traceBox() const { return trace_; }
  QComboBox* windowBox() const { return window_; }
  QComboBox* scaleBox() const { return scale_; }  ///< 0 amplitude, 1 PSD
  QCheckBox* logFrequency() const { return log_x_; }
  QCheckBox* logMagnitude() const { return log_y_; }
  QDoubleSpinBox* peakFloor() const { return floor_; }
  QTableWidget* peakTable() const { return table_; }

 signals:
  void updated();

 protected:
  void showEvent(QShowEvent* e) override;

 private:
  struct Input {
    int id;
    QString name;
    QColor colour;
    std::vector<double> t, x;
    bool truncated;
  };
  struct Output {
    int id;
    QString name;
    QColor colour;
    bool truncated;
    model::TraceSpectrum result;
  };
  void start();
  void show_results(const std::vector<Output>& out);
  void apply_axes();

  const RunListModel& runs_;
  DisplayUnits units_;
  double t_lo_ = -std::numeric_limits<double>::infinity(), t_hi_ = std::numeric_limits<double>::infinity();
  QComboBox *trace_, *window_, *scale_;
  QCheckBox *log_x_, *log_y_;
  QDoubleSpinBox* floor_;
  QCustomPlot* plot_;
  QTableWidget* table_;
  QLabel* note_;
  QTimer debounce_;
  // One FFT at a time, on a worker thread; results shown when it ends.
  WorkerHandoff<std::monostate, std::vector<Output>> fft_{10};
  bool again_ = false;  ///< inputs changed while computing
  std::vector<RunPeak> peaks_;
};

}  // namespace smc::ui
