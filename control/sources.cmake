# The sources of control/, listed once (cmake/smc_sources.cmake): read by control/CMakeLists.txt and by
# the firmware build (hardware/firmware/CMakeLists.txt).
include(${CMAKE_CURRENT_LIST_DIR}/../cmake/smc_sources.cmake)
smc_source_list(SMC_CONTROL
  TARGET
    controller_params.cpp
    drive.cpp
    drive_params.cpp
    excitation.cpp
    gain_check.cpp
    ident_sequence.cpp
    param_spec.cpp
    position_controller.cpp
    reference.cpp
    vector_control.cpp
  HOST
    param_format.cpp  # format_range: snprintf, text for the CLI, GUI and host driver
)
