# app: the executables. smc-sim is the headless command line.
add_executable(smc-sim
  smc_sim_main.cpp
  cli_dol.cpp
  cli_params.cpp
  cli_bench.cpp
  cli_run.cpp
  cli_compare.cpp
  cli_check_gains.cpp
  scenario_args.cpp
)
target_link_libraries(smc-sim PRIVATE smc_model smc_control CLI11::CLI11 smc_warnings)
install(TARGETS smc-sim RUNTIME DESTINATION bin)
target_compile_definitions(smc-sim PRIVATE SMC_VERSION="${PROJECT_VERSION}")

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
