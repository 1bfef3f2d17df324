#pragma once
// smc-link capture: the triggered capture's part of a run (app/link_main.cpp runs the scenario).
//
// Inputs:  the link's capture signals (TargetLink::capture_status, capture_received, capture_failed),
//          the request, the output folder, and the end of the run (run_ended with its exit code).
// Outputs: DIR/capture.csv (mode single) or DIR/capture-N.csv (normal, auto), each a hardware
//          recording with t = 0 at the trigger (hardware/target_capture.h); a line per capture on
//          stdout; the exit code once the run is over and no capture is on its way: 1 a failure
//          (not armed, a file not written), 4 no capture, 3 a capture or the run with samples missing,
//          else 0.
#include <QElapsedTimer>
#include <QString>
#include <QTimer>
#include <cstdint>
#include <functional>

#include "hardware/target_link.h"

namespace smc::app {

class CaptureRun {
 public:
  /// Connects to `link`'s capture signals; on_armed is called once the target took CAPTURE_ARM.
  void connect(hardware::TargetLink& link, const QString& out_dir, const hardware::CaptureRequest& request,
               std::function<void()> on_armed, std::function<void(int)> done);
  /// The run is over with exit code `code` (0, or 3: samples missing): ends once no capture is coming
  /// (a triggered or transferring one: at most kWaitMs).
  void run_ended(int code);
  bool armed() const { return armed_; }

  static constexpr int kWaitMs = 10000;  ///< after the run, the most a capture on its way is waited for
  static constexpr int kGraceMs = 500;   ///< and at least this long (a CAPTURE_STATUS may still come)

 private:
  void on_capture(const hardware::CaptureResult& c);
  void poll();
  void finish(int code);

  hardware::TargetLink* link_ = nullptr;
  QString out_dir_;
  hardware::CaptureRequest request_;
  std::function<void()> on_armed_;
  std::function<void(int)> done_;
  bool armed_ = false;
  bool finished_ = false;
  bool failed_ = false;  ///< a file could not be written
  int written_ = 0, incomplete_ = 0;
  std::uint32_t announced_ = 0;  ///< the newest capture the target said it sends
  std::uint32_t received_ = 0;   ///< the newest capture that arrived
  bool triggered_ = false;       ///< the last CAPTURE_STATUS said triggered (post samples to come)
  bool run_over_ = false;
  int run_code_ = 0;
  QElapsedTimer since_end_;
  QTimer poll_;
};

}  // namespace smc::app
