# control: the code that runs on a target. No Qt, no heap, no exceptions, no RTTI, no clock reads.
# The file list is control/sources.cmake (shared with the firmware build); the host adds the HOST files.
include(sources.cmake)
add_library(smc_control STATIC ${SMC_CONTROL_SOURCES} ${SMC_CONTROL_HOST_SOURCES})
smc_layer_library(smc_control)
target_link_libraries(smc_control PRIVATE smc_target_code smc_warnings)
# The current loop's step is inline (control/vector_control.h): the code that ticks a drive compiles
# it, and model/CMakeLists.txt turns GCC's SLP vectorisation off for the closed loop, where it costs.
