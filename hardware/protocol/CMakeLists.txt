# protocol: the link protocol shared by the host and every target (framing, CRCs, typed messages,
# schema hash, sequence accounting). Like control/: no Qt, no heap, no exceptions, no RTTI.
# The file list is sources.cmake (shared with the fuzzer and the firmware build).
include(sources.cmake)
add_library(smc_protocol STATIC ${SMC_PROTOCOL_SOURCES})
smc_layer_library(smc_protocol)
target_link_libraries(smc_protocol PRIVATE smc_target_code smc_warnings)
