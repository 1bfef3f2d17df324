# app: the executables. smc-sim is the headless command line.
add_executable(smc-sim
  smc_sim_main.cpp
  cli_dol.cpp
  cli_params.cpp
  cli_bench.cpp
)
target_link_libraries(smc-sim PRIVATE smc_model smc_control CLI11::CLI11 smc_warnings)
install(TARGETS smc-sim RUNTIME DESTINATION bin)
