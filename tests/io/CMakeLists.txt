smc_add_test(test_csv SOURCES test_csv.cpp LIBS smc_io)
