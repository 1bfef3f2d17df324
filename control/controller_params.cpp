#include "control/controller_params.h"

#include <cstring>

namespace smc::control {

namespace {

#define SMC_GAIN_TABLE_ROW(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) \
  {{#name, sym, unit, def, lo, hi, loinc, hiinc, integ, help}, &ControllerGains::name},
const FieldSpec<ControllerGains, real_t> kGainTable[] = {SMC_CONTROLLER_GAINS(SMC_GAIN_TABLE_ROW)};
#undef SMC_GAIN_TABLE_ROW

// Indexed by the enum value: the one place the names are spelt.
constexpr const char* kNames[kControllerCount] = {"hosm",    "sgn",     "slotine",     "ppi",
                                                  "sigmoid", "lpf-sgn", "reaching-law"};

}  // namespace

const char* controller_name(ControllerKind kind) noexcept {
  const auto i = static_cast<std::size_t>(kind);
  return i < kControllerCount ? kNames[i] : "?";
}

bool parse_controller(const char* name, ControllerKind& kind) noexcept {
  if (name == nullptr) return false;
  for (const ControllerKind k : kAllControllerKinds) {
    if (std::strcmp(name, controller_name(k)) == 0) {
      kind = k;
      return true;
    }
  }
  return false;
}

std::span<const FieldSpec<ControllerGains, real_t>> controller_gain_table() noexcept {
  return kGainTable;
}

}  // namespace smc::control
