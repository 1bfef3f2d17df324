#pragma once
// The Target dock's Capture group: the target's triggered capture (hardware/target_capture.h).
//
//   channel (the target's telemetry channels), level, edge, pre / post samples, mode (single,
//   normal, auto), Arm / Force / Disarm; the status (idle, armed, triggered, transferring, with the
//   last capture); each capture that arrives is written to the recordings folder as
//   capture-STAMP-N.csv (a hardware recording, t = 0 at the trigger) and opened as a run ("REC ...")
//   in the plots, through its own RecordingSource.
// Every request goes to the link's thread (LinkThread::call); answers come as queued signals.
#include <QGroupBox>
#include <functional>

#include "hardware/target_link.h"
#include "model/scenario.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSpinBox;

namespace smc::hardware {
class LinkThread;
}

namespace smc::ui {

class RunFeed;
class RecordingSource;

class CaptureBox : public QGroupBox {
  Q_OBJECT
 public:
  /// `scenario`: the editor's, which a capture is shown with (its start time is t = 0 of the run);
  /// `folder`: where captures are written.
  CaptureBox(hardware::LinkThread& link, RunFeed& feed, std::function<model::Scenario()> scenario,
             std::function<QString()> folder, QWidget* parent = nullptr);

  /// Arms with the fields' settings; false (reason shown) when the link is not up or a field is bad.
  bool arm();
  void force();
  void disarm();

  QComboBox* channelCombo() const { return channel_; }
  QDoubleSpinBox* levelSpin() const { return level_; }
  QComboBox* edgeCombo() const { return edge_; }
  QComboBox* modeCombo() const { return mode_; }
  QSpinBox* preSpin() const { return pre_; }
  QSpinBox* postSpin() const { return post_; }
  QPushButton* armButton() const { return arm_; }
  QPushButton* forceButton() const { return force_; }
  QLabel* statusLabel() const { return status_; }
  QString last_file() const { return last_file_; }  ///< the last capture written
  int captures_shown() const { return shown_; }

 signals:
  void message(const QString& text, int timeout_ms);
  /// A capture was written to `path` and added to the run list.
  void captureShown(const QString& path);

 private:
  void on_status(const protocol::CaptureStatus& st);
  void on_capture(const hardware::CaptureResult& c);
  void show_text(const QString& text, bool ok);
  void update_buttons();

  hardware::LinkThread& link_;
  std::function<model::Scenario()> scenario_;
  std::function<QString()> folder_;
  RecordingSource* source_;
  QVector<hardware::ChannelInfo> channels_;
  hardware::TargetInfo info_;
  hardware::LinkState state_ = hardware::LinkState::disconnected;
  protocol::CaptureState capture_state_ = protocol::CaptureState::idle;
  QString last_file_;
  int shown_ = 0;

  QComboBox *channel_, *edge_, *mode_;
  QDoubleSpinBox* level_;
  QSpinBox *pre_, *post_;
  QPushButton *arm_, *force_, *disarm_;
  QLabel* status_;
};

}  // namespace smc::ui
