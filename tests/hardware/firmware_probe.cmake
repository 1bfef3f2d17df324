# A no-heap probe (cmake -P): builds TARGET in the firmware's build tree BUILD_DIR and checks the
# outcome. EXPECT non-empty: the build must FAIL and its output match the regular expression EXPECT
# (the reason), and the probe's ELF must not be left behind. EXPECT empty: the build must succeed.
execute_process(COMMAND "${CMAKE_COMMAND}" --build "${BUILD_DIR}" --target "${TARGET}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(log "${out}${err}")
string(REGEX REPLACE "[ \t\r\n]+" " " log "${log}")  # CMake wraps long messages: match across lines
if(EXPECT STREQUAL "")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${TARGET} should link, but the build failed:\n${log}")
  endif()
  message(STATUS "${TARGET} links, as it should")
  return()
endif()
if(rc EQUAL 0)
  message(FATAL_ERROR "${TARGET} linked although it uses a forbidden symbol: the no-heap check did not bite\n${log}")
endif()
if(NOT log MATCHES "${EXPECT}")
  message(FATAL_ERROR "${TARGET} failed, but not with '${EXPECT}':\n${log}")
endif()
if(EXISTS "${BUILD_DIR}/probes/${TARGET}.elf")
  message(FATAL_ERROR "${TARGET} failed but its ELF was left behind (the next build would take it as up to date)")
endif()
string(REGEX MATCH "${EXPECT}" line "${log}")
message(STATUS "${TARGET} refused, as it should: ${line}")
