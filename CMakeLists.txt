cmake_minimum_required(VERSION 3.25)
project(smc_workbench VERSION 0.2.0 LANGUAGES CXX
        DESCRIPTION "Tuning workbench for sliding-mode position control of an induction machine")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(SMC_WERROR "Treat warnings as errors on the project's own code" ON)
option(SMC_BUILD_TESTS "Build the Qt Test suite" ON)
set(SMC_SANITIZE "" CACHE STRING "Sanitizers to build with: '', 'address,undefined' or 'thread'")

# Warnings apply to the project's targets only (system headers of Qt, CLI11, Eigen are exempt).
add_library(smc_warnings INTERFACE)
target_compile_options(smc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion $<$<BOOL:${SMC_WERROR}>:-Werror>)
# Code that runs on a target (control/, hardware/protocol/): no exceptions, no RTTI, even on the host.
add_library(smc_target_code INTERFACE)
target_compile_options(smc_target_code INTERFACE -fno-exceptions -fno-rtti)

# Math functions never report through errno in this project; without it sqrt is one instruction
# and calls to libm can be inlined. (No -ffast-math: NaN and infinity checks must keep working.)
add_compile_options(-fno-math-errno)
if(SMC_SANITIZE)
  add_compile_options(-fsanitize=${SMC_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SMC_SANITIZE})
endif()

find_package(Qt6 6.4 REQUIRED COMPONENTS Core Network SerialPort Test Widgets PrintSupport Svg)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 2.1 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(QCustomPlotQt6 REQUIRED)
find_package(Ceres 2.0 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)  # BOBYQA: the tuner's polish (model/tune.h)

# Dependency direction: app -> ui -> {model, hardware} -> {control, io}, one line per library in
# cmake/layers.cmake; each library exposes only its own headers (smc_layer_library). io (host-only file
# formats: CSV) depends on nothing of the project; control and hardware/protocol never use it (target code).
include(cmake/layers.cmake)
add_subdirectory(control)
add_subdirectory(io)
add_subdirectory(model)
add_subdirectory(identify)
add_subdirectory(hardware)
add_subdirectory(ui)
add_subdirectory(app)
# The firmware for the emulated Cortex-M4F board (issue 9), cross-compiled as a project of its own.
include(cmake/firmware.cmake)

if(SMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
install(DIRECTORY resources/scenarios resources/sweeps resources/tunes DESTINATION share/smc-workbench)
