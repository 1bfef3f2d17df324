#include "hardware/firmware/app/channels.h"

namespace smc::fw {

protocol::TelemetryHeader telemetry_header() noexcept {
  static_assert(kTelemetryChannelCount <= protocol::kMaxChannels);
  protocol::TelemetryHeader h;
  h.channel_count = static_cast<std::uint8_t>(kTelemetryChannelCount);
  for (std::size_t c = 0; c < kTelemetryChannelCount; ++c) {
    h.channels[c].name.assign(kTelemetryChannels[c].name);
    h.channels[c].unit.assign(kTelemetryChannels[c].unit);
    h.channels[c].scale = 1.0f;
  }
  return h;
}

}  // namespace smc::fw
