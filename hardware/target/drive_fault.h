#pragma once
// The protocol's fault code for a drive's trip (control/drive_limits.h DriveTrip): one mapping for
// every target. Target code: no heap, no exceptions.
#include "control/drive_limits.h"
#include "hardware/protocol/messages.h"

namespace smc::target {

constexpr protocol::FaultCode fault_of(control::DriveTrip trip) noexcept {
  switch (trip) {
    case control::DriveTrip::none:
      return protocol::FaultCode::none;
    case control::DriveTrip::watchdog:
      return protocol::FaultCode::heartbeat_timeout;
    case control::DriveTrip::overcurrent:
      return protocol::FaultCode::overcurrent;
    case control::DriveTrip::overspeed:
      return protocol::FaultCode::overspeed;
    case control::DriveTrip::travel_limit:
      return protocol::FaultCode::travel_limit;
    case control::DriveTrip::run_length:
      return protocol::FaultCode::run_length;
  }
  return protocol::FaultCode::internal;
}

}  // namespace smc::target
