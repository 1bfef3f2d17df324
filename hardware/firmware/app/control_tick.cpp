#include "hardware/firmware/app/control_tick.h"

namespace smc::fw {

void control_tick() noexcept {}

}  // namespace smc::fw
