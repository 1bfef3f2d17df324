#pragma once
// A JSON Schema (draft 2020-12) of scenario documents, generated from the parameter tables, for
// editors and external validators. The loader (scenario_io.h) enforces the same rules itself.
#include <string>

namespace smc::model {

std::string scenario_json_schema();

}  // namespace smc::model
