#pragma once
// Processor-in-the-loop from the host (docs/protocol.md, "Processor-in-the-loop"): a blocking,
// lock-step client of one target over TCP or a serial device, used as the closed loop's remote drive.
//
// Inputs:  an endpoint; a scenario (its gains, effective drive parameters, reference and controller
//          are uploaded and read back before the run).
// Outputs: per current-loop tick, the target's PIL_COMMAND for the readings the host's plant gives
//          (model::RemoteDrive::step); counters (steps, round-trip times).
// Behaviour: HELLO handshake, parameter upload with read-back (a value the target rounds, e.g. to
//          float, is accepted when it equals the rounded value), SELECT_CONTROLLER, SET_REFERENCE,
//          START_RUN mode pil, then one PIL_SENSORS / PIL_COMMAND exchange per tick, each within
//          `step_timeout_ms`; STOP at the end. Every failure is a sentence in error(). Blocking is
//          right here: this is a command-line tool's worker, never a UI thread.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "hardware/protocol/frame.h"
#include "hardware/protocol/messages.h"
#include "model/closed_loop.h"
#include "model/scenario.h"

namespace smc::app {

class PilClient final : public model::RemoteDrive {
 public:
  PilClient() = default;
  PilClient(const PilClient&) = delete;
  PilClient& operator=(const PilClient&) = delete;
  ~PilClient();

  /// "host:port" / "tcp://host:port" or a serial device path ("/dev/ttyACM0@921600").
  bool open(const std::string& endpoint, int timeout_ms = 10000);
  /// Handshake (once per connection), upload, start the PIL run. false: error() says why.
  bool start(const model::Scenario& s);
  /// Ends the run (STOP and its answers).
  bool stop();

  bool step(const control::DriveSensors& in, Out& out, std::string& why) override;

  const std::string& error() const { return error_; }
  const protocol::Hello& target_hello() const { return theirs_; }
  std::uint32_t steps() const { return step_; }
  /// Round-trip times of the PIL exchanges [µs], in order.
  const std::vector<float>& rtt_us() const { return rtt_us_; }
  int step_timeout_ms = 3000;

 private:
  bool send_frame(const std::uint8_t* data, std::size_t n);
  template <typename M>
  bool send(const M& m);
  /// Waits for the next frame of type `type` (others are handled: an unsolicited STATUS faulted
  /// fails, and so does a STATUS refusing `request`, the command this waits on); false on timeout or
  /// link loss.
  bool wait_for(protocol::MsgType type, protocol::Frame& out, int timeout_ms, std::uint8_t answers = 0,
                std::uint8_t request = 0);
  bool handshake();
  bool fail(const std::string& why);

  int fd_ = -1;
  protocol::FrameDecoder decoder_;
  std::vector<std::vector<std::uint8_t>> pending_;  ///< decoded frames not yet consumed: type byte first
  std::vector<std::uint8_t> held_;                  ///< the frame wait_for() returned (its payload)
  protocol::Hello theirs_{};
  bool handshaken_ = false;
  bool running_ = false;
  std::uint32_t step_ = 0;
  std::vector<float> rtt_us_;
  std::string error_;
};

}  // namespace smc::app
