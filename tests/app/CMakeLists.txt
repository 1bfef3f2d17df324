smc_add_test(test_smc_sim_cli SOURCES test_smc_sim_cli.cpp LIBS Qt6::Core)
target_compile_definitions(test_smc_sim_cli PRIVATE SMC_SIM_PATH="$<TARGET_FILE:smc-sim>")
add_dependencies(test_smc_sim_cli smc-sim)
