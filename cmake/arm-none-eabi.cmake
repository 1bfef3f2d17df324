# CMake toolchain file: bare-metal Arm (arm-none-eabi-gcc/g++ with newlib), as Debian 12 packages it
# (gcc-arm-none-eabi, libnewlib-arm-none-eabi, libstdc++-arm-none-eabi-newlib). Used by the firmware
# build, hardware/firmware/ (the top-level build passes it to that project). CPU and ABI flags are the
# board's (hardware/firmware/boards/<board>/board.cmake), not the toolchain's.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

find_program(SMC_ARM_CXX arm-none-eabi-g++)
find_program(SMC_ARM_CC arm-none-eabi-gcc)
if(NOT SMC_ARM_CXX OR NOT SMC_ARM_CC)
  message(FATAL_ERROR "arm-none-eabi-gcc/g++ not found: install the Debian package gcc-arm-none-eabi "
                      "(scripts/deps.sh lists it)")
endif()
set(CMAKE_C_COMPILER "${SMC_ARM_CC}")
set(CMAKE_CXX_COMPILER "${SMC_ARM_CXX}")
set(CMAKE_ASM_COMPILER "${SMC_ARM_CC}")

# A bare-metal link needs a linker script and start-up code: check the compilers on a static library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Never pick up the host's libraries or headers.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
