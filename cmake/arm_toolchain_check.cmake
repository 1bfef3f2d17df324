# smc_check_arm_toolchain(CPU_FLAGS...): the bare-metal toolchain the firmware needs is complete, or a
# FATAL_ERROR naming the Debian package to install. Called at configure time by the top-level build
# (so a missing package never turns into a silent skip or a late build error) and by the firmware
# project itself (hardware/firmware/). Sets SMC_ARM_CXX in the cache.
function(smc_check_arm_toolchain)
  set(flags ${ARGN})
  find_program(SMC_ARM_CXX arm-none-eabi-g++)
  if(NOT SMC_ARM_CXX)
    message(FATAL_ERROR "The firmware needs arm-none-eabi-g++: install the Debian package gcc-arm-none-eabi "
                        "(scripts/deps.sh installs it)")
  endif()
  set(probe_dir "${CMAKE_BINARY_DIR}/CMakeFiles/smc_arm_toolchain_check")
  file(MAKE_DIRECTORY "${probe_dir}")
  # C library (newlib) headers and its nano variant.
  file(WRITE "${probe_dir}/c.cpp" "#include <string.h>\n#include <stdint.h>\n")
  execute_process(COMMAND "${SMC_ARM_CXX}" ${flags} -std=c++20 -fsyntax-only "${probe_dir}/c.cpp"
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  execute_process(COMMAND "${SMC_ARM_CXX}" ${flags} -print-file-name=nano.specs
                  OUTPUT_VARIABLE nano OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT rc EQUAL 0 OR NOT IS_ABSOLUTE "${nano}")
    message(FATAL_ERROR "arm-none-eabi-g++ has no C library (newlib headers or nano.specs missing): install "
                        "the Debian package libnewlib-arm-none-eabi (scripts/deps.sh installs it)\n${err}")
  endif()
  # C++ standard library headers and libstdc++_nano (not pulled in by --no-install-recommends).
  file(WRITE "${probe_dir}/cxx.cpp" "#include <array>\n#include <cstdint>\n#include <span>\n#include <atomic>\n")
  execute_process(COMMAND "${SMC_ARM_CXX}" ${flags} -std=c++20 -fsyntax-only "${probe_dir}/cxx.cpp"
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
  execute_process(COMMAND "${SMC_ARM_CXX}" ${flags} -print-file-name=libstdc++_nano.a
                  OUTPUT_VARIABLE libstdcxx OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT rc EQUAL 0 OR NOT IS_ABSOLUTE "${libstdcxx}")
    message(FATAL_ERROR "arm-none-eabi-g++ has no C++ standard library (headers or libstdc++_nano.a missing): "
                        "install the Debian package libstdc++-arm-none-eabi-newlib (scripts/deps.sh installs "
                        "it)\n${err}")
  endif()
endfunction()
