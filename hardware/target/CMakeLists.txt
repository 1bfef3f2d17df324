# target: a target's side of the conversation (session logic, watchdog, telemetry batching), shared by
# the virtual target smc-target and any MCU build. Like control/: no Qt, no heap, no exceptions, no RTTI.
# The file list is sources.cmake (shared with the firmware build).
include(sources.cmake)
add_library(smc_target_core STATIC ${SMC_TARGET_CORE_SOURCES})
smc_layer_library(smc_target_core)
target_link_libraries(smc_target_core PRIVATE smc_target_code smc_warnings)
