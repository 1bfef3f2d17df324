# control: the code that runs on a target. No Qt, no heap, no exceptions, no RTTI, no clock reads.
add_library(smc_control STATIC
  controller_params.cpp
  gain_check.cpp
  param_spec.cpp
  position_controller.cpp
  reference.cpp
  drive_params.cpp
  vector_control.cpp
)
target_include_directories(smc_control PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(smc_control PRIVATE smc_target_code smc_warnings)
