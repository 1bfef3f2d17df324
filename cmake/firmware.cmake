# The firmware of the emulated board (hardware/firmware/, its own CMake project, cross-compiled with
# cmake/arm-none-eabi.cmake), built by every configuration of this build (every preset: release, debug,
# asan-ubsan, tsan) through ExternalProject: its flags are its own (-O2, float, no sanitizers), whatever
# the host build's. Result: ${CMAKE_BINARY_DIR}/smc-firmware-mps2-an386.elf and its .size.txt.
# A missing toolchain package is a configure error naming the package, never a silent skip.
include(ExternalProject)
include(${PROJECT_SOURCE_DIR}/hardware/firmware/boards/mps2-an386/board.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/arm_toolchain_check.cmake)
smc_check_arm_toolchain(${SMC_BOARD_CPU_FLAGS})

set(SMC_FIRMWARE_ELF "${CMAKE_BINARY_DIR}/smc-firmware-mps2-an386.elf")
set(SMC_FIRMWARE_BUILD_DIR "${CMAKE_BINARY_DIR}/firmware/build")
# Its own Ninja does not share the parent's job limit: keep it small on a shared machine.
set(SMC_FIRMWARE_JOBS 2 CACHE STRING "Parallel jobs of the firmware's own build")
ExternalProject_Add(smc_firmware
  SOURCE_DIR "${PROJECT_SOURCE_DIR}/hardware/firmware"
  PREFIX "${CMAKE_BINARY_DIR}/firmware"
  BINARY_DIR "${SMC_FIRMWARE_BUILD_DIR}"
  CMAKE_ARGS
    -DCMAKE_TOOLCHAIN_FILE=${PROJECT_SOURCE_DIR}/cmake/arm-none-eabi.cmake
    -DCMAKE_BUILD_TYPE=
    -DSMC_VERSION=${PROJECT_VERSION}
    -DSMC_BOARD=mps2-an386
    -DSMC_FIRMWARE_OUTPUT_DIR=${CMAKE_BINARY_DIR}
  BUILD_COMMAND ${CMAKE_COMMAND} --build <BINARY_DIR> --parallel ${SMC_FIRMWARE_JOBS}
  BUILD_ALWAYS ON  # its own build decides what is out of date (it sees the shared target code too)
  INSTALL_COMMAND ""
  BUILD_BYPRODUCTS "${SMC_FIRMWARE_ELF}" "${CMAKE_BINARY_DIR}/smc-firmware-mps2-an386.size.txt"
)
