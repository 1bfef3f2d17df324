# The identification plan and the estimate upload (hardware/ident_plan/ident_plan.h): shared by smc-link
# and the workbench; the host driver plus identify/'s test scenarios.
add_library(smc_ident_plan STATIC ident_plan.cpp)
smc_layer_library(smc_ident_plan)
target_link_libraries(smc_ident_plan PRIVATE nlohmann_json::nlohmann_json Qt6::Core smc_warnings)
