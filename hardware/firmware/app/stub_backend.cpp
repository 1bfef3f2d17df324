#include "hardware/firmware/app/stub_backend.h"

#include "hardware/firmware/app/channels.h"

namespace smc::fw {

StubBackend::StubBackend(std::uint32_t f_current_Hz, std::uint32_t position_divider) noexcept
    : header_(telemetry_header()), f_current_Hz_(f_current_Hz), position_divider_(position_divider) {
  protocol::find_param("f_current_Hz", f_current_id_);
  protocol::find_param("position_divider", divider_id_);
}

protocol::ParamStatus StubBackend::check_write(protocol::ParamId id, double value) const noexcept {
  // The loop rates define the tick rate the HELLO announced: only the value in force may be written.
  if (id == f_current_id_ && value != f_current_Hz_) return protocol::ParamStatus::read_only;
  if (id == divider_id_ && value != position_divider_) return protocol::ParamStatus::read_only;
  return protocol::ParamStatus::ok;
}

}  // namespace smc::fw
