
smc_add_test(test_squirrel_cage_limit SOURCES test_squirrel_cage_limit.cpp LIBS smc_model smc_control)
smc_add_test(test_steady_state SOURCES test_steady_state.cpp LIBS smc_model smc_control)
smc_add_test(test_power_balance SOURCES test_power_balance.cpp LIBS smc_model smc_control)
smc_add_test(test_friction SOURCES test_friction.cpp LIBS smc_model smc_control)
smc_add_test(test_integrator SOURCES test_integrator.cpp LIBS smc_model smc_control Eigen3::Eigen)
