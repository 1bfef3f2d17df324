#include "control/controller_params.h"

#include <cstring>

namespace smc::control {

namespace {

#define SMC_GAIN_TABLE_ROW(owner, name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) \
  {SMC_PARAM_SPEC(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help), &ControllerGains::name},
const FieldSpec<ControllerGains, real_t> kGainTable[] = {SMC_CONTROLLER_GAINS(SMC_GAIN_TABLE_ROW)};
#undef SMC_GAIN_TABLE_ROW

#define SMC_GAIN_OWNER(owner, name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) owner,
constexpr int kGainOwners[] = {SMC_CONTROLLER_GAINS(SMC_GAIN_OWNER)};
#undef SMC_GAIN_OWNER
static_assert(std::size(kGainOwners) == std::size(kGainTable));

}  // namespace

const char* controller_name(ControllerKind kind) noexcept {
  const auto i = static_cast<std::size_t>(kind);
  return i < kControllerCount ? kControllers[i].name : "?";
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

bool controller_uses_gain(ControllerKind kind, std::size_t row) noexcept {
  if (row >= std::size(kGainOwners)) return false;
  return kGainOwners[row] == gain_owner::all || kGainOwners[row] == static_cast<int>(kind);
}

bool controller_uses_gain(ControllerKind kind, const char* key) noexcept {
  if (key == nullptr) return false;
  for (std::size_t i = 0; i < std::size(kGainTable); ++i)
    if (std::strcmp(kGainTable[i].spec.key, key) == 0) return controller_uses_gain(kind, i);
  return false;
}

}  // namespace smc::control
