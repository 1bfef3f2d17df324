#pragma once
// TargetLink's private parts shared by its two source files.
#include <array>

#include "hardware/target_link.h"

namespace smc::hardware {

// The decode targets of the two large messages, allocated once (about 1 KB each).
struct TargetLink::RxBuffers {
  protocol::TelemetryHeader header;
  protocol::Telemetry telemetry;
  protocol::CaptureData capture;
};

struct TargetLink::Upload {
  QVector<ParamAssignment> items;
  QVector<double> originals;
  enum class Phase { read, write, rollback } phase = Phase::read;
  int index = 0;
  int written = 0;  ///< items[0 .. written) hold the new value on the target
  UploadResult result;
  QString rollback_problems;
};

template <typename M>
QByteArray TargetLink::frame_of(const M& m) const {
  std::array<std::uint8_t, protocol::kMaxFrameSize> buf{};
  const std::size_t n = protocol::encode_message(m, buf);
  return QByteArray(reinterpret_cast<const char*>(buf.data()), static_cast<qsizetype>(n));
}

}  // namespace smc::hardware
