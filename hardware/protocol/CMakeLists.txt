# protocol: the link protocol shared by the host and every target (framing, CRCs, typed messages,
# schema hash, sequence accounting). Like control/: no Qt, no heap, no exceptions, no RTTI.
add_library(smc_protocol STATIC
  crc.cpp
  frame.cpp
  messages.cpp
  params.cpp
  schema.cpp
  sequence.cpp
)
target_include_directories(smc_protocol PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(smc_protocol PRIVATE smc_control smc_target_code smc_warnings)
