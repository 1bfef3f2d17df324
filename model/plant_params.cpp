#include "model/plant_params.h"

namespace smc::model {

#define SMC_TABLE_ROW(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help) \
  {SMC_PARAM_SPEC(name, sym, unit, def, lo, hi, loinc, hiinc, integ, help), &PlantParams::name},

namespace {
const FieldSpec<PlantParams> kPlantTable[] = {SMC_PLANT_PARAMS(SMC_TABLE_ROW)};
}

std::span<const FieldSpec<PlantParams>> plant_param_table() {
  return kPlantTable;
}

}  // namespace smc::model
