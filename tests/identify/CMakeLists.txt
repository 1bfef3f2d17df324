# The identification engine (issue 11): replay, fit, refusals.
smc_add_test(test_identify SOURCES test_identify.cpp LIBS smc_identify smc_model smc_control)
smc_add_test(test_commission SOURCES test_commission.cpp LIBS smc_identify smc_model smc_control)
