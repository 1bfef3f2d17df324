# libFuzzer targets of the file readers (clang only), like tests/hardware's fuzz_decoder: the readers'
# sources are compiled again with coverage instrumentation and ASan + UBSan, and each target runs as a
# ctest for a bounded time (SMC_FUZZ_SECONDS each) over a seed corpus from resources/ and corpus/.
#   fuzz_scenario   model/scenario_io.cpp (JSON, and --set assignments)
#   fuzz_session    ui/session_io.cpp (session JSON and CBOR; no QApplication needed)
#   fuzz_csv        model/reference_table.cpp and model/load.cpp over io/csv.cpp (reference tables,
#                   load profiles)
#   fuzz_recording  hardware/telemetry_recorder.cpp over io/csv.cpp (the reader, and the writer's escaping)
option(SMC_FUZZ_READERS "Build the libFuzzer targets of the file readers (needs clang)" ON)
set(SMC_FUZZ_SECONDS 20 CACHE STRING "Seconds each reader fuzzer runs under ctest")
if(NOT (SMC_FUZZ_READERS AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang"))
  return()
endif()

set(fuzz_flags -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
# The readers' part of the model once, instrumented, for every target (not the closed loop: CI time).
set(model_sources json_check.cpp scenario_io.cpp scenario.cpp load.cpp reference_table.cpp plant_params.cpp
    plant_sim.cpp inverter.cpp sensors.cpp)
list(TRANSFORM model_sources PREPEND "${PROJECT_SOURCE_DIR}/model/")
add_library(smc_model_fuzz OBJECT ${model_sources} ${PROJECT_SOURCE_DIR}/io/csv.cpp)
target_include_directories(smc_model_fuzz PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(smc_model_fuzz PRIVATE -fsanitize=fuzzer-no-link ${fuzz_flags})
target_link_libraries(smc_model_fuzz PRIVATE smc_control Eigen3::Eigen nlohmann_json::nlohmann_json smc_warnings)

function(smc_add_fuzzer name)
  cmake_parse_arguments(F "" "DICT" "SOURCES;LIBS;SEEDS" ${ARGN})
  add_executable(${name} ${F_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${fuzz_flags})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${F_LIBS} smc_warnings)
  set(corpus "${CMAKE_CURRENT_BINARY_DIR}/corpus-${name}")
  file(MAKE_DIRECTORY "${corpus}")
  set(dict)
  if(F_DICT)
    set(dict "-dict=${CMAKE_CURRENT_SOURCE_DIR}/${F_DICT}")
  endif()
  # The first folder collects what the run finds; the seed folders are only read.
  add_test(NAME ${name}
           COMMAND ${name} -max_total_time=${SMC_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
                   -max_len=65536 -print_final_stats=1 ${dict}
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${name}- "${corpus}" ${F_SEEDS})
  set_tests_properties(${name} PROPERTIES TIMEOUT 180
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1;QT_QPA_PLATFORM=offscreen")
endfunction()

set(corpus_src "${CMAKE_CURRENT_SOURCE_DIR}/corpus")
smc_add_fuzzer(fuzz_scenario SOURCES fuzz_scenario.cpp $<TARGET_OBJECTS:smc_model_fuzz>
               LIBS smc_control Eigen3::Eigen nlohmann_json::nlohmann_json
               SEEDS "${PROJECT_SOURCE_DIR}/resources/scenarios" "${corpus_src}/scenario" DICT json.dict)
smc_add_fuzzer(fuzz_csv SOURCES fuzz_csv.cpp $<TARGET_OBJECTS:smc_model_fuzz>
               LIBS smc_control Eigen3::Eigen nlohmann_json::nlohmann_json SEEDS "${corpus_src}/csv")
smc_add_fuzzer(fuzz_session SOURCES fuzz_session.cpp ${PROJECT_SOURCE_DIR}/ui/session_io.cpp
               $<TARGET_OBJECTS:smc_model_fuzz>
               LIBS smc_control Eigen3::Eigen nlohmann_json::nlohmann_json Qt6::Core Qt6::Gui
               SEEDS "${corpus_src}/session" DICT json.dict)
smc_add_fuzzer(fuzz_recording SOURCES fuzz_recording.cpp ${PROJECT_SOURCE_DIR}/hardware/telemetry_recorder.cpp
               ${PROJECT_SOURCE_DIR}/io/csv.cpp
               LIBS Qt6::Core nlohmann_json::nlohmann_json SEEDS "${corpus_src}/recording")
