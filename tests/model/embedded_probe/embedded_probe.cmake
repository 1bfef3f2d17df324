# Cross-compiles probe.cpp for a Cortex-M4F with the firmware's flags (warnings as errors, among them
# -Wdouble-promotion), links it twice keeping only what one entry point reaches (--gc-sections) and
# checks the symbols: the per-tick step must reach no heap and no soft-float double routine, the
# configure path no heap. Prints the RAM (.bss) of the plant object and the code size of each path.
# Invoked by ctest: cmake -DGXX=... -DNM=... -DSIZE=... -DSRC_DIR=... -DOUT_DIR=... -P this file.
set(flags -std=c++20 -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -O2 -fno-exceptions
          -fno-rtti -Wall -Wextra -Wpedantic -Wshadow -Wdouble-promotion -Wconversion -Werror
          -fno-math-errno -ffunction-sections -fdata-sections)
file(MAKE_DIRECTORY ${OUT_DIR})
set(obj ${OUT_DIR}/probe.o)
execute_process(COMMAND ${GXX} ${flags} -I${SRC_DIR} -c ${SRC_DIR}/tests/model/embedded_probe/probe.cpp -o ${obj}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cross compilation of the probe failed")
endif()
execute_process(COMMAND ${SIZE} ${obj} OUTPUT_VARIABLE size_obj)
message(STATUS "probe object (bss = the EmbeddedPlant<float> object):\n${size_obj}")

set(heap "malloc|calloc|realloc|free|_sbrk|_Znw|_Zna|_Zdl|_Zda")
set(soft_double "__aeabi_d|__aeabi_f2d|__aeabi_[iul]+2d|__aeabi_l2d|df[23]$|sfdf|dfsf|dfsi|sidf|didf")
foreach(entry probe_step probe_configure)
  set(elf ${OUT_DIR}/${entry}.elf)
  execute_process(COMMAND ${GXX} ${flags} -nostartfiles -Wl,--gc-sections -Wl,-e,${entry} ${obj} -lm -o ${elf}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "link for ${entry} failed: ${err}")
  endif()
  execute_process(COMMAND ${NM} ${elf} OUTPUT_VARIABLE syms)
  execute_process(COMMAND ${SIZE} ${elf} OUTPUT_VARIABLE size_elf)
  message(STATUS "${entry}:\n${size_elf}")
  string(REPLACE "\n" ";" lines "${syms}")
  set(bad "")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^.* " "" sym "${line}")
    if(sym MATCHES "^(${heap})")
      list(APPEND bad ${sym})
    endif()
    if(entry STREQUAL "probe_step" AND sym MATCHES "(${soft_double})")
      list(APPEND bad ${sym})
    endif()
  endforeach()
  if(bad)
    message(FATAL_ERROR "${entry} reaches forbidden symbols: ${bad}")
  endif()
  if(NOT syms MATCHES "probe_step|probe_configure")
    message(FATAL_ERROR "${entry}: entry point missing from the link (check the probe)")
  endif()
endforeach()
message(STATUS "step path: no heap, no double; configure path: no heap")
