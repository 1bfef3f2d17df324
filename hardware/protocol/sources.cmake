# The sources of hardware/protocol/, listed once (cmake/smc_sources.cmake): read by this folder's
# CMakeLists.txt, the fuzzer (tests/hardware) and the firmware build (hardware/firmware/CMakeLists.txt).
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/smc_sources.cmake)
smc_source_list(SMC_PROTOCOL
  TARGET
    auth.cpp
    crc.cpp
    frame.cpp
    messages.cpp
    params.cpp
    schema.cpp
    sequence.cpp
)
