#include "control/drive_params.h"

namespace smc::control {

#define SMC_DRIVE_ROW(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) \
  {SMC_PARAM_SPEC(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help), &DriveParams::name},

namespace {
const FieldSpec<DriveParams, real_t> kDriveTable[] = {SMC_DRIVE_PARAMS(SMC_DRIVE_ROW)};
}

std::span<const FieldSpec<DriveParams, real_t>> drive_param_table() {
  return kDriveTable;
}

}  // namespace smc::control
