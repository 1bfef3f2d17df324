#pragma once
// The Target panel's "Execution" group: the target's execution profile (STATS, hardware/target_stats.h).
//
//   input:  show_stats(TargetStats) for each STATS the link delivers; show_unavailable(why) when the
//           target does not report one; clear() for a new connection
//   output: labels for the control rate, the cost per control tick (mean / max / last, in the target's
//           counter units and in µs), load (mean / max %, a bar of the mean), overruns (red when > 0),
//           the interrupt's start jitter, stack high-water mark and the telemetry frames the target
//           dropped; "not reported" for what the target cannot measure (a 0 in STATS)
//
// Display only: it holds no link and never waits on one.
#include <QGroupBox>
#include <QString>
#include <vector>

#include "hardware/protocol/messages.h"

class QLabel;
class QProgressBar;

namespace smc::ui {

class TargetStatsView : public QGroupBox {
  Q_OBJECT
 public:
  explicit TargetStatsView(QWidget* parent = nullptr);

  void show_stats(const protocol::TargetStats& stats);
  void show_unavailable(const QString& why);
  void clear();  ///< "-" everywhere: nothing received on this connection yet

  /// "rate", "cost", "load", "overruns", "jitter", "stack", "dropped", "note"; nullptr for another key.
  QLabel* valueLabel(const QString& key) const;
  QProgressBar* loadBar() const { return load_bar_; }
  int stats_received() const { return received_; }  ///< STATS shown since the last clear()

 private:
  QLabel* add_row(const QString& key, const QString& name, const QString& tooltip);
  void set_all(const QString& text);

  std::vector<std::pair<QString, QLabel*>> labels_;
  QProgressBar* load_bar_ = nullptr;
  int received_ = 0;
};

}  // namespace smc::ui
