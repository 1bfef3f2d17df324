smc_add_test(test_protocol_crc SOURCES test_protocol_crc.cpp LIBS smc_protocol)
smc_add_test(test_protocol_frame SOURCES test_protocol_frame.cpp LIBS smc_protocol)
smc_add_test(test_protocol_sequence SOURCES test_protocol_sequence.cpp LIBS smc_protocol)
smc_add_test(test_protocol_messages SOURCES test_protocol_messages.cpp LIBS smc_protocol)
smc_add_test(test_protocol_schema SOURCES test_protocol_schema.cpp LIBS smc_protocol)
smc_add_test(test_protocol_no_alloc SOURCES test_protocol_no_alloc.cpp LIBS smc_protocol)
# docs/protocol.md against the code: its generated tables (smc-protocol-doc --check), and the schema
# hash computed from those tables alone.
smc_add_test(test_protocol_doc SOURCES test_protocol_doc.cpp LIBS smc_protocol Qt6::Core)
target_compile_definitions(test_protocol_doc PRIVATE SMC_PROTOCOL_DOC="${PROJECT_SOURCE_DIR}/docs/protocol.md")
add_test(NAME protocol_doc COMMAND smc-protocol-doc --check ${PROJECT_SOURCE_DIR}/docs/protocol.md)
# The dispatch's compile-time check: a receiver without a handler for one of its messages does not
# compile (dispatch_probe.cpp; the complete variant must compile, so the failure is that one).
foreach(variant complete incomplete)
  set(probe_define "")
  if(variant STREQUAL "complete")
    set(probe_define "-DSMC_PROBE_COMPLETE")
  endif()
  add_test(NAME protocol_dispatch_${variant}
           COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -Wall -Werror -I${PROJECT_SOURCE_DIR}
                   ${probe_define} ${CMAKE_CURRENT_SOURCE_DIR}/dispatch_probe.cpp)
endforeach()
set_tests_properties(protocol_dispatch_incomplete PROPERTIES WILL_FAIL TRUE)
# Recordings: hostile header text round-trips (issue 10).
smc_add_test(test_recording SOURCES test_recording.cpp LIBS smc_hardware Qt6::Core)

# The target side (hardware/target, smc-target) and the host side (hardware/, over pty and TCP).
include(target_tests.cmake)
include(link_tests.cmake)
# The firmware of the emulated Cortex-M4F board: no-heap probes and the boot under QEMU.
include(firmware_tests.cmake)

# libFuzzer target of the frame and message decoders (clang only). The protocol sources are compiled
# into it again with coverage instrumentation; it runs as a ctest for a bounded time under ASan/UBSan.
option(SMC_FUZZ "Build the libFuzzer target of the protocol decoder (needs clang)" ON)
if(SMC_FUZZ AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  include(${PROJECT_SOURCE_DIR}/hardware/protocol/sources.cmake)
  add_executable(fuzz_decoder fuzz_decoder.cpp ${SMC_PROTOCOL_SOURCES})
  target_include_directories(fuzz_decoder PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(fuzz_decoder PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
                         -fno-omit-frame-pointer -fno-exceptions -fno-rtti)
  target_link_options(fuzz_decoder PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_decoder PRIVATE smc_control smc_warnings)
  set(fuzz_corpus "${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus")
  file(MAKE_DIRECTORY "${fuzz_corpus}")
  add_test(NAME fuzz_decoder
           COMMAND fuzz_decoder -max_total_time=20 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
                   -dict=${CMAKE_CURRENT_SOURCE_DIR}/fuzz_decoder.dict
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/fuzz-decoder- "${fuzz_corpus}")
  set_tests_properties(fuzz_decoder PROPERTIES TIMEOUT 120
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
endif()
