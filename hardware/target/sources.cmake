# The sources of hardware/target/, listed once (cmake/smc_sources.cmake): read by this folder's
# CMakeLists.txt and by the firmware build (hardware/firmware/CMakeLists.txt).
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/smc_sources.cmake)
smc_source_list(SMC_TARGET_CORE
  TARGET
    capture.cpp
    session.cpp
)
