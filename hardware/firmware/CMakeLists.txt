# smc-firmware: the SMC Workbench target for an MCU board, a CMake project of its own, cross-compiled
# with cmake/arm-none-eabi.cmake. The top-level build adds it through ExternalProject (cmake/firmware.cmake);
# on its own:
#   cmake -S hardware/firmware -B build/fw -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake
#   cmake --build build/fw
# It compiles the target code of control/, hardware/protocol/ and hardware/target/ from the same file
# lists as the desktop build (their sources.cmake), in single precision (SMC_REAL_T_FLOAT), with the
# board's start-up, drivers and linker script (boards/<SMC_BOARD>/) and the application (app/).
cmake_minimum_required(VERSION 3.25)

get_filename_component(SMC_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
if(NOT SMC_VERSION)  # the top-level project's version, when configured on its own
  file(STRINGS "${SMC_ROOT}/CMakeLists.txt" version_line REGEX "^project\\(smc_workbench VERSION")
  string(REGEX MATCH "VERSION ([0-9.]+)" _ "${version_line}")
  set(SMC_VERSION "${CMAKE_MATCH_1}")
endif()
project(smc_firmware VERSION ${SMC_VERSION} LANGUAGES CXX
        DESCRIPTION "SMC Workbench target firmware for an MCU board")

if(NOT CMAKE_CROSSCOMPILING OR NOT CMAKE_CXX_COMPILER MATCHES "arm-none-eabi-g\\+\\+$")
  message(FATAL_ERROR "hardware/firmware is cross-compiled: configure it with "
                      "-DCMAKE_TOOLCHAIN_FILE=${SMC_ROOT}/cmake/arm-none-eabi.cmake")
endif()

set(SMC_BOARD "mps2-an386" CACHE STRING "The board to build for (a folder of hardware/firmware/boards)")
set(SMC_FIRMWARE_OUTPUT_DIR "${CMAKE_BINARY_DIR}" CACHE PATH "Where the ELF and its size file go")
include(boards/${SMC_BOARD}/board.cmake)
include(${SMC_ROOT}/cmake/arm_toolchain_check.cmake)
smc_check_arm_toolchain(${SMC_BOARD_CPU_FLAGS})
include(cmake/no_heap.cmake)
find_program(SMC_ARM_NM arm-none-eabi-nm REQUIRED)
find_program(SMC_ARM_SIZE arm-none-eabi-size REQUIRED)

# The target code, from the lists the desktop build reads (HOST files are left out).
include(${SMC_ROOT}/control/sources.cmake)
include(${SMC_ROOT}/hardware/protocol/sources.cmake)
include(${SMC_ROOT}/hardware/target/sources.cmake)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Compile flags of everything in the image (the build type adds nothing: the image is always -O2).
add_library(smc_fw_flags INTERFACE)
target_compile_options(smc_fw_flags INTERFACE
  ${SMC_BOARD_CPU_FLAGS} -O2 -g -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-math-errno
  -ffunction-sections -fdata-sections
  -Wall -Wextra -Wpedantic -Wshadow -Wdouble-promotion -Wconversion -Werror)
target_compile_definitions(smc_fw_flags INTERFACE SMC_REAL_T_FLOAT)
target_include_directories(smc_fw_flags INTERFACE ${SMC_ROOT})
foreach(config DEBUG RELEASE RELWITHDEBINFO MINSIZEREL)
  set(CMAKE_CXX_FLAGS_${config} "")
endforeach()

# One object library per part, so the linker map tells their sizes apart (post_link.cmake).
add_library(smc_fw_control OBJECT ${SMC_CONTROL_SOURCES})
add_library(smc_fw_protocol OBJECT ${SMC_PROTOCOL_SOURCES})
add_library(smc_fw_session OBJECT ${SMC_TARGET_CORE_SOURCES})
add_library(smc_fw_board OBJECT ${SMC_BOARD_SOURCES})
foreach(lib smc_fw_control smc_fw_protocol smc_fw_session smc_fw_board)
  target_link_libraries(${lib} PRIVATE smc_fw_flags)
endforeach()

# smc_firmware_image(NAME SOURCES...): an ELF of the parts above plus SOURCES, linked without heap or
# printf, checked and measured after the link (post_link.cmake).
function(smc_firmware_image name)
  add_executable(${name} ${ARGN})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" RUNTIME_OUTPUT_DIRECTORY "${SMC_FIRMWARE_OUTPUT_DIR}")
  target_compile_definitions(${name} PRIVATE SMC_FIRMWARE_ID="smc-firmware ${SMC_BOARD} ${SMC_VERSION}")
  list(TRANSFORM SMC_NO_HEAP_SYMBOLS PREPEND "-Wl,--wrap=" OUTPUT_VARIABLE wraps)
  set(map "${CMAKE_CURRENT_BINARY_DIR}/${name}.map")
  target_link_options(${name} PRIVATE ${SMC_BOARD_CPU_FLAGS} -specs=nano.specs -specs=nosys.specs -nostartfiles
                      -Wl,--gc-sections -T${SMC_BOARD_LINKER_SCRIPT} -Wl,-Map=${map} ${wraps})
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS ${SMC_BOARD_LINKER_SCRIPT})
  target_link_libraries(${name} PRIVATE smc_fw_control smc_fw_protocol smc_fw_session smc_fw_board
                        smc_fw_flags m)
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -DELF=$<TARGET_FILE:${name}> -DMAP=${map} -DNM=${SMC_ARM_NM}
            -DSIZE=${SMC_ARM_SIZE} -DSIZE_FILE=$<TARGET_FILE_DIR:${name}>/${name}.size.txt
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/post_link.cmake
    VERBATIM)
endfunction()

set(SMC_FIRMWARE_APP_SOURCES
  app/main.cpp
  app/channels.cpp
  app/options.cpp
  app/drive_backend.cpp
  app/text.cpp
  app/uart_sink.cpp
)
smc_firmware_image(smc-firmware-${SMC_BOARD} ${SMC_FIRMWARE_APP_SOURCES})

# The proof that the no-heap checks bite (tests/hardware/firmware_tests.cmake): the firmware plus one
# probe of probe/ each, built only on request; all but the clean one must fail to link.
set(SMC_FIRMWARE_PROBES clean malloc new snprintf own_malloc)
foreach(probe IN LISTS SMC_FIRMWARE_PROBES)
  smc_firmware_image(smc-firmware-probe-${probe} ${SMC_FIRMWARE_APP_SOURCES} probe/${probe}.cpp)
  set_target_properties(smc-firmware-probe-${probe} PROPERTIES EXCLUDE_FROM_ALL ON
                        RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/probes")
endforeach()
