#pragma once
// The telemetry channels of the firmware: the 12 channels of smc-target (app/target_backend.h,
// names and units of model/sample.h kSampleColumns), as a target-side constant table, so a host sees
// the same TELEMETRY_HEADER from the emulated MCU as from the virtual target. Scale 1 everywhere.
// (A copy of the strings, not of the model code: the firmware does not link model/.)
#include <cstddef>

#include "hardware/protocol/messages.h"

namespace smc::fw {

struct ChannelSpec {
  const char* name;
  const char* unit;
};

inline constexpr ChannelSpec kTelemetryChannels[] = {
    {"theta_ref", "rad"}, {"theta", "rad"},       {"omega_ref", "rad/s"}, {"omega", "rad/s"},
    {"theta_err", "rad"}, {"omega_err", "rad/s"}, {"i_qse_ref", "A"},     {"i_qse", "A"},
    {"i_dse", "A"},       {"s", "rad/s"},         {"v_dse", "V"},         {"v_qse", "V"},
};
inline constexpr std::size_t kTelemetryChannelCount = std::size(kTelemetryChannels);

/// The TELEMETRY_HEADER of kTelemetryChannels.
protocol::TelemetryHeader telemetry_header() noexcept;

}  // namespace smc::fw
