# app: the executables. smc-sim is the headless command line.
add_executable(smc-sim
  smc_sim_main.cpp
  cli_dol.cpp
  cli_params.cpp
  cli_bench.cpp
  cli_run.cpp
  cli_compare.cpp
  cli_check_gains.cpp
  cli_identify.cpp
  cli_commission.cpp
  cli_tune.cpp
  cli_sweep.cpp
  cli_spectrum.cpp
  cli_freqresp.cpp
  sample_table.cpp
  scenario_args.cpp
)
target_link_libraries(smc-sim PRIVATE smc_identify smc_model smc_control smc_io nlohmann_json::nlohmann_json CLI11::CLI11 smc_warnings)
install(TARGETS smc-sim RUNTIME DESTINATION bin)
target_compile_definitions(smc-sim PRIVATE SMC_VERSION="${PROJECT_VERSION}"
                           SMC_SOURCE_SWEEPS_DIR="${PROJECT_SOURCE_DIR}/resources/sweeps")

# smc-workbench: the GUI (issue 4), a thin shell over ui/.
add_executable(smc-workbench workbench_main.cpp)
set_target_properties(smc-workbench PROPERTIES AUTOMOC ON)
target_link_libraries(smc-workbench PRIVATE smc_ui Qt6::Widgets QCustomPlotQt6::QCustomPlotQt6 smc_model smc_control smc_warnings)
target_compile_definitions(smc-workbench PRIVATE SMC_VERSION="${PROJECT_VERSION}")
install(TARGETS smc-workbench RUNTIME DESTINATION bin)
install(FILES ${PROJECT_SOURCE_DIR}/resources/smc-workbench.desktop DESTINATION share/applications)
install(FILES ${PROJECT_SOURCE_DIR}/resources/smc-workbench.svg DESTINATION share/icons/hicolor/scalable/apps)

# smc-workbench-bench: figures for the GUI (docs/gui-benchmark.md); prints, never fails; not in ctest.
add_executable(smc-workbench-bench workbench_bench.cpp)
target_link_libraries(smc-workbench-bench PRIVATE smc_ui Qt6::Widgets QCustomPlotQt6::QCustomPlotQt6 smc_model smc_control smc_warnings)

# smc-target: the virtual target (issue 5): the link protocol on a serial device or TCP, control/ against
# the simulated plant in real time. POSIX I/O, no Qt.
add_executable(smc-target target_main.cpp target_backend.cpp target_io.cpp scenario_args.cpp)
target_link_libraries(smc-target PRIVATE smc_key_auth smc_target_core smc_protocol smc_model smc_control CLI11::CLI11 smc_warnings)
target_compile_definitions(smc-target PRIVATE SMC_VERSION="${PROJECT_VERSION}")
install(TARGETS smc-target RUNTIME DESTINATION bin)

# smc-link-bench: telemetry throughput host <- smc-target (README "Performance"); prints, never fails.
add_executable(smc-link-bench link_bench.cpp)
target_link_libraries(smc-link-bench PRIVATE smc_hardware smc_model smc_control Qt6::Core Qt6::Network Qt6::SerialPort smc_warnings)
add_dependencies(smc-link-bench smc-target)

# smc-link: the hardware link on the command line (ports, info, get, set, run with recording).
add_executable(smc-link link_main.cpp link_cli.cpp link_run.cpp link_capture.cpp link_identify.cpp link_pil.cpp pil_client.cpp scenario_args.cpp)
target_link_libraries(smc-link PRIVATE smc_ident_plan smc_hardware smc_identify smc_model smc_io smc_protocol smc_control Qt6::Core Qt6::Network Qt6::SerialPort
                      nlohmann_json::nlohmann_json
                      CLI11::CLI11 smc_warnings)
install(TARGETS smc-link RUNTIME DESTINATION bin)

# smc-protocol-doc: the generated tables of docs/protocol.md (messages, enums, parameter tables,
# controller and reference kinds) from the protocol's interface description; the ctest protocol_doc
# runs it with --check.
add_executable(smc-protocol-doc protocol_doc_main.cpp)
target_link_libraries(smc-protocol-doc PRIVATE smc_protocol smc_control smc_warnings)

# Each executable includes app/'s own headers as "app/..." (cmake/layers.cmake: app is on top).
foreach(exe smc-sim smc-workbench smc-workbench-bench smc-target smc-link-bench smc-link smc-protocol-doc)
  smc_top_headers(${exe} app)
endforeach()
