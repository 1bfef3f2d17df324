# control: the code that runs on a target. No Qt, no heap, no exceptions, no RTTI, no clock reads.
# The file list is control/sources.cmake (shared with the firmware build); the host adds the HOST files.
include(sources.cmake)
add_library(smc_control STATIC ${SMC_CONTROL_SOURCES} ${SMC_CONTROL_HOST_SOURCES})
smc_layer_library(smc_control)
target_link_libraries(smc_control PRIVATE smc_target_code smc_warnings)
# GCC's SLP vectoriser pairs the d and q halves of the current loop into vector lanes and then
# recomputes some of them; off for this file the paper run executes fewer instructions (README
# "Performance" has the callgrind figure) with the same results (only the operations' packing changes).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(vector_control.cpp PROPERTIES COMPILE_OPTIONS -fno-tree-slp-vectorize)
endif()
