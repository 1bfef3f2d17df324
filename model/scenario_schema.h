#pragma once
// A JSON Schema (draft 2020-12) of scenario documents, generated from the parameter tables, for
// editors and external validators. The loader (scenario_io.h) enforces the same rules itself.
#include <nlohmann/json_fwd.hpp>
#include <string>

#include "control/param_spec.h"

namespace smc::model {

std::string scenario_json_schema();

/// The schema of one table row's value: its type, range (and "inf" where allowed), enumeration
/// names, description and default. Shared with the other documents' schemas (model/tune_spec.h).
nlohmann::json param_json_schema(const control::ParamSpec& p);

}  // namespace smc::model
