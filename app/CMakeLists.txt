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
