# target: a target's side of the conversation (session logic, watchdog, telemetry batching), shared by
# the virtual target smc-target and any MCU build. Like control/: no Qt, no heap, no exceptions, no RTTI.
add_library(smc_target_core STATIC
  session.cpp
)
target_include_directories(smc_target_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(smc_target_core PUBLIC smc_protocol smc_control PRIVATE smc_target_code smc_warnings)
