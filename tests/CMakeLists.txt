# Qt Test suites, grouped by folder, registered with ctest and run headless.
set(CMAKE_AUTOMOC ON)
function(smc_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE Qt6::Test ${T_LIBS} smc_warnings)
  smc_top_headers(${name} tests)  # "tests/support/..."; the libraries' headers come with T_LIBS
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 600)
endfunction()

# The same test once more on a real X server (Xvfb, the xcb platform users run) as NAME_xvfb, label
# xvfb. Not in sanitizer builds: the X client libraries are not instrumented and keep caches for life.
find_program(SMC_XVFB_RUN xvfb-run)
function(smc_add_xvfb_test name)
  if(NOT SMC_XVFB_RUN OR SMC_SANITIZE)
    return()
  endif()
  add_test(NAME ${name}_xvfb COMMAND ${SMC_XVFB_RUN} -a -s "-screen 0 1400x900x24" $<TARGET_FILE:${name}>)
  set_tests_properties(${name}_xvfb PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=xcb" LABELS "xvfb" TIMEOUT 600)
endfunction()

add_subdirectory(control)
add_subdirectory(io)
add_subdirectory(model)
add_subdirectory(identify)
add_subdirectory(app)
add_subdirectory(ui)
add_subdirectory(hardware)
add_subdirectory(fuzz)
add_subdirectory(slurm)

# The layering (cmake/layers.cmake) over every source file, and no OPTIONAL include of project files.
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)

# A deliberate race that the tsan preset must report (not a test: it fails by design; see the file).
if(SMC_SANITIZE STREQUAL "thread")
  add_executable(tsan_race_probe EXCLUDE_FROM_ALL support/tsan_race_probe.cpp)
  target_link_libraries(tsan_race_probe PRIVATE Qt6::Core smc_warnings)
endif()
