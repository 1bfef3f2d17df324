#pragma once
// TargetLink's private parts shared by its two source files.
#include "hardware/target_link.h"

namespace smc::hardware {

// The decode targets of the two large messages, allocated once (about 1 KB each).
struct TargetLink::RxBuffers {
  protocol::TelemetryHeader header;
  protocol::Telemetry telemetry;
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

}  // namespace smc::hardware
