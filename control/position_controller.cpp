#include "control/position_controller.h"

namespace smc::control {

void reset(PositionControllerState& state) noexcept {
  state = PositionControllerState{};
}

}  // namespace smc::control
