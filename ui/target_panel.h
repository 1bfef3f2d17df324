#pragma once
// The Target dock: the workbench's side of the hardware link (hardware/target_link.h).
//
//   endpoint (serial port or host:port, parse_endpoint's error shown as typed), baud, Connect /
//   Disconnect, auto-reconnect, the link timeout; the link state with its reason; the target's identity; the
//   link counters (refreshed from counters_changed); the target's execution profile (Execution group,
//   ui/target_stats_view.h, from stats_received); the raw byte inspector (every 500 ms while shown);
//   "Apply gains to target" (the scenario's controller gains, optionally the drive parameters,
//   written with read-back; the driver rolls back on a refusal); Start / Stop a hardware run
//   (the scenario's controller and reference, a decimation, a per-run CSV recording); the target's
//   triggered capture (Capture group, ui/target_capture_box.h: every tick around a trigger, shown as a run).
//
// A hardware run's bookkeeping is TargetRunSource's (ui/target_run_source.h), a SampleSource given
// to the window's RunFeed: the run reaches the run list, plots and metrics as a simulated one does.
// This panel builds the widgets, drives the link and re-emits the feed's events for its own run
// (hardwareRunStarted / hardwareSamples / hardwareRunFinished).
//
// The TargetLink runs in a LinkThread: every request is queued to it, every answer arrives as a
// queued signal. Nothing here waits for the link (the only blocking call is LinkThread's
// destructor, which closes the port on exit).
#include <QLabel>
#include <QTimer>
#include <QWidget>
#include <memory>
#include <vector>

#include "hardware/target_link.h"
#include "model/sample.h"
#include "model/scenario.h"

class QCheckBox;
class QComboBox;
class QLineEdit;
class QPlainTextEdit;
class QPushButton;
class QSpinBox;

namespace smc::hardware {
class LinkThread;
}

namespace smc::ui {

class IdentSource;
class RunFeed;
class ScenarioPanel;
class TargetLinkHandle;
class TargetRunSource;

class TargetStatsView;
class CaptureBox;

/// A one-line label showing its whole text when it fits, else elided in the middle (both ends of
/// a path stay readable), the whole text in its tooltip.
class ElidedLabel : public QLabel {
 public:
  explicit ElidedLabel(QWidget* parent = nullptr);
  void set_full_text(const QString& text);
  QString full_text() const { return full_; }

 protected:
  void resizeEvent(QResizeEvent* e) override;

 private:
  void elide();
  QString full_;
};

class TargetPanel : public QWidget {
  Q_OBJECT
 public:
  /// use_settings: remember the recent endpoints and the baud rate in QSettings.
  /// Hardware runs go into `feed` (its run list and plots).
  TargetPanel(ScenarioPanel* scenario, RunFeed& feed, bool use_settings, QWidget* parent = nullptr);
  ~TargetPanel() override;

  /// Parses the endpoint field and starts connecting; false (and the reason shown) if it does not parse.
  bool connect_target();
  void disconnect_target();
  /// Uploads the scenario's controller gains (and its drive parameters if that box is checked).
  void apply_gains();
  /// Uploads any assignments (tests, scripts); the result arrives as uploadFinished().
  void apply_params(const QVector<hardware::ParamAssignment>& values, bool validate_locally = true);
  /// Starts a hardware run of the scenario's controller and reference; false (reason shown) if the
  /// link is not ready or the scenario cannot be sent.
  bool start_hardware_run();
  void stop_hardware_run();  ///< stops the run; in faulted state acknowledges the fault
  void refresh_inspector();  ///< asks the link for its hex dump (inspector_dump_ready)

  /// The Identify dock's target source for one identification (IdentDock::TargetSourceFactory):
  /// null with `why_not` set unless the link is ready with no hardware run, upload or identification
  /// under way. Its recordings go to recordings_dir()/identify-STAMP.
  std::shared_ptr<IdentSource> make_ident_source(QString& why_not);
  /// The link can take an identification now or has one under way (the dock's "target" source).
  bool ident_available() const { return ident_available_; }
  bool identifying() const { return identifying_; }
  /// Writes the drive estimates drive.est_* of `s` (as its drive resolves them) with read-back, all or
  /// nothing; the result arrives as estimatesUploaded() (and uploadFinished()). false (reason in
  /// `why_not`) when the link cannot take it now.
  bool upload_estimates(const model::Scenario& s, QString& why_not);

  hardware::LinkState state() const { return state_; }
  QString state_reason() const { return reason_; }
  const hardware::LinkCounters& counters() const { return counters_; }
  const hardware::TargetInfo& target_info() const { return info_; }
  const hardware::UploadResult& last_upload() const { return last_upload_; }
  int hardware_run() const;  ///< id of the run in progress, -1 if none
  TargetRunSource* runSource() const { return source_; }
  /// Where hardware runs are recorded: ~/.local/share/smc-workbench/recordings (generic data).
  static QString recordings_dir();
  /// Where they were recorded before: the application data folder's, which organisation and
  /// application name "smc-workbench" doubled (~/.local/share/smc-workbench/smc-workbench/recordings).
  static QString legacy_recordings_dir();
  /// For File > Open recording: recordings_dir(), or the legacy folder while only it holds any.
  static QString open_recording_dir();

  QComboBox* endpointCombo() const { return endpoint_; }
  QComboBox* baudCombo() const { return baud_; }
  QCheckBox* autoReconnectBox() const { return auto_reconnect_; }
  QCheckBox* driveParamsBox() const { return with_drive_; }
  QCheckBox* recordBox() const { return record_; }
  QSpinBox* decimationSpin() const { return decimation_; }
  QSpinBox* linkTimeoutSpin() const { return silence_; }
  QPushButton* connectButton() const { return connect_; }
  QPushButton* disconnectButton() const { return disconnect_; }
  QPushButton* applyButton() const { return apply_; }
  QPushButton* startButton() const { return start_; }
  QPushButton* stopButton() const { return stop_; }
  QLabel* endpointErrorLabel() const { return endpoint_error_; }
  QLabel* stateLabel() const { return state_label_; }
  QLabel* identityLabel() const { return identity_; }
  QLabel* uploadLabel() const { return upload_label_; }
  QLabel* runLabel() const { return run_label_; }
  ElidedLabel* recordingLabel() const { return recording_label_; }
  QLineEdit* keyFileEdit() const { return key_file_; }
  QLabel* counterLabel(const QString& key) const;  ///< "bytes_rx", "crc_errors", "rtt", ...
  QPlainTextEdit* inspector() const { return inspector_; }
  TargetStatsView* statsView() const { return stats_; }
  CaptureBox* captureBox() const { return capture_; }

 signals:
  void message(const QString& text, int timeout_ms);  ///< for the status bar
  void stateChanged(smc::hardware::LinkState state, const QString& reason);
  void uploadFinished(const smc::hardware::UploadResult& result);
  void hardwareRunStarted(int id);
  /// Samples appended to run `id` (already in its record): for the plots.
  void hardwareSamples(int id, const std::vector<smc::model::Sample>& batch);
  void hardwareRunFinished(int id);
  /// ident_available() changed (connected, a hardware run started or ended, disconnected).
  void identAvailabilityChanged(bool available, const QString& label);
  /// The result of upload_estimates(); `message` adds the current-loop gains the target derives.
  void estimatesUploaded(bool ok, const QString& message);

 private:
  static QString coloured(const QString& text, bool ok);  ///< green or red HTML for the labels
  void build_ui();
  void on_state(hardware::LinkState s, const QString& reason);
  void on_handshake(const hardware::TargetInfo& info, const QVector<hardware::ChannelInfo>& channels);
  void on_counters(const hardware::LinkCounters& c);
  void on_upload(const hardware::UploadResult& r);
  void on_run_started();
  void on_run_finished(const hardware::RunSummary& summary);
  void on_command_failed(const QString& why);
  void on_endpoint_edited(const QString& text);
  void update_buttons();
  void remember_endpoint(const QString& text);
  void show_run_message(const QString& text, bool ok);

  ScenarioPanel* scenario_;
  RunFeed& feed_;
  bool use_settings_;
  std::unique_ptr<hardware::LinkThread> link_;
  std::shared_ptr<TargetLinkHandle> handle_;  ///< link_ for the identification's worker thread
  TargetRunSource* source_;

  hardware::LinkState state_ = hardware::LinkState::disconnected;
  QString reason_;
  hardware::LinkCounters counters_;
  hardware::TargetInfo info_;
  hardware::UploadResult last_upload_;
  bool upload_busy_ = false;
  bool start_pending_ = false;
  bool identifying_ = false;      ///< an identification owns the link
  bool ident_available_ = false;  ///< as last emitted by identAvailabilityChanged
  QString estimates_message_;     ///< an estimates upload is under way: its derived gains, else empty
  QString connected_text_;        ///< the endpoint text of the current connection (for the recent list)

  QString run_recording_;  ///< of the hardware run in progress
  QTimer inspector_timer_;

  QComboBox *endpoint_, *baud_;
  QCheckBox *auto_reconnect_, *with_drive_, *record_;
  QSpinBox *decimation_, *silence_;
  QPushButton *connect_, *disconnect_, *apply_, *start_, *stop_, *refresh_;
  QLabel *endpoint_error_, *state_label_, *identity_, *upload_label_, *run_label_;
  ElidedLabel* recording_label_;
  QLineEdit* key_file_;
  std::vector<std::pair<QString, QLabel*>> counter_labels_;
  QPlainTextEdit* inspector_;
  TargetStatsView* stats_;
  CaptureBox* capture_;
};

}  // namespace smc::ui
