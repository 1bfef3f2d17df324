#pragma once
// A placeholder drive for the firmware until the real one (control::Drive with an on-target plant)
// replaces it: it has the channel list and the fixed loop rates of the firmware, but refuses every
// run (begin_run: invalid_value), so the link, the parameters and the handshake can be tested on the
// emulated board already. Inputs: the session's calls. Outputs: refusals; no telemetry.
#include <cstdint>

#include "hardware/target/session.h"

namespace smc::fw {

class StubBackend final : public target::TargetBackend {
 public:
  /// The firmware's fixed rates: writes that change f_current_Hz or position_divider are read_only.
  StubBackend(std::uint32_t f_current_Hz, std::uint32_t position_divider) noexcept;

  const protocol::TelemetryHeader& channels() const noexcept override { return header_; }
  protocol::ParamStatus check_write(protocol::ParamId id, double value) const noexcept override;
  protocol::CommandResult begin_run(const protocol::ParamSet&, control::ControllerKind) noexcept override {
    return protocol::CommandResult::invalid_value;  // no drive yet
  }
  bool tick(std::span<float>, protocol::FaultCode& fault) noexcept override {
    fault = protocol::FaultCode::internal;  // never called: no run starts
    return false;
  }
  void set_gains(const control::ControllerGains&) noexcept override {}
  void set_command_scale(control::real_t) noexcept override {}
  void end_run() noexcept override {}

 private:
  protocol::TelemetryHeader header_;
  protocol::ParamId f_current_id_{};
  protocol::ParamId divider_id_{};
  double f_current_Hz_;
  double position_divider_;
};

}  // namespace smc::fw
