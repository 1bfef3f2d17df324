# target: a target's side of the link (session logic, watchdog, telemetry batching). Filled by issue 5.
add_library(smc_target_core INTERFACE)
