#pragma once
// The Frequency response dock (View > Frequency response): the Bode plot - gain [dB] and phase [deg]
// over a log frequency axis - of the current or the speed loop of every visible, finished run that
// carries an excitation, overlaid in the runs' colours, with each run's -3 dB bandwidth, gain margin and
// phase margin (and their frequencies) in a table. Points of low coherence are not drawn.
//
// Inputs: the run list; the dock's choices: the loop (closed loop T or loop gain L is plotted), the
// signal (chirp or PRBS), its amplitude and the chirp's f0..f1. A run's excitation is its scenario's
// (excite.*); a hardware run or an opened recording, which holds no scenario of its own excitation, is
// analysed with the dock's (set it to what the target ran). *Run* asks for a simulation of the editor's
// scenario with the dock's excitation (runRequested(); the main window runs it on its worker thread like
// any run, so it joins the run list, the plots and this dock).
// Output: the plots, the table, results() and the signal updated(). The computation is
// model::analyse_samples, as `smc-sim freqresp`; it runs on a worker thread on copies of the samples,
// debounced, so the UI thread never waits for it.
#include <QTimer>
#include <QWidget>
#include <variant>
#include <vector>

#include "control/excitation.h"
#include "model/freq_response.h"
#include "ui/worker_handoff.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QTableWidget;
class QCustomPlot;

namespace smc::ui {

class RunListModel;

class FreqResponseView : public QWidget {
  Q_OBJECT
 public:
  explicit FreqResponseView(const RunListModel& runs, QWidget* parent = nullptr);
  ~FreqResponseView() override;  ///< waits for a computation in progress

  /// The dock's excitation (the table's defaults with the dock's loop, signal, amplitude, f0, f1).
  control::ExciteParams excitation() const;
  control::ExciteLoop loop() const;
  void schedule();
  bool busy() const;

  struct RunResult {
    int id;
    QString run;
    model::FreqResponse response;
  };
  const std::vector<RunResult>& results() const { return results_; }
  QSize sizeHint() const override { return {520, 160}; }
  QCustomPlot* gainPlot() const { return gain_; }
  QCustomPlot* phasePlot() const { return phase_; }
  QComboBox* loopBox() const { return loop_; }
  QComboBox* signalBox() const { return signal_; }
  QComboBox* showBox() const { return show_; }  ///< 0: closed loop T, 1: loop gain L
  QPushButton* runButton() const { return run_; }
  QTableWidget* table() const { return table_; }

 signals:
  void runRequested(const control::ExciteParams& excitation);
  void updated();

 protected:
  void showEvent(QShowEvent* e) override;

 private:
  struct Input {
    int id;
    QString name;
    QColor colour;
    std::vector<model::Sample> samples;
    control::ExciteParams excite;
    double T_pos_s;
  };
  struct Output {
    int id;
    QString name;
    QColor colour;
    model::FreqResponse response;
  };
  void start();
  void show_results(const std::vector<Output>& out);

  const RunListModel& runs_;
  QComboBox *loop_, *signal_, *show_;
  QDoubleSpinBox *amplitude_, *f0_, *f1_;
  QPushButton* run_;
  QCustomPlot *gain_, *phase_;
  QTableWidget* table_;
  QLabel* note_;
  QTimer debounce_;
  // One analysis at a time, on a worker thread; results shown when it ends (as the Spectrum dock).
  WorkerHandoff<std::monostate, std::vector<Output>> worker_{10};
  bool again_ = false;  ///< inputs changed while computing
  std::vector<RunResult> results_;
};

}  // namespace smc::ui
