
smc_add_test(test_squirrel_cage_limit SOURCES test_squirrel_cage_limit.cpp LIBS smc_model smc_control)
smc_add_test(test_steady_state SOURCES test_steady_state.cpp LIBS smc_model smc_control)
smc_add_test(test_power_balance SOURCES test_power_balance.cpp LIBS smc_model smc_control)
smc_add_test(test_friction SOURCES test_friction.cpp LIBS smc_model smc_control)
smc_add_test(test_integrator SOURCES test_integrator.cpp LIBS smc_model smc_control Eigen3::Eigen)
smc_add_test(test_inverter SOURCES test_inverter.cpp LIBS smc_model smc_control)
smc_add_test(test_sensors SOURCES test_sensors.cpp LIBS smc_model smc_control)
smc_add_test(test_load SOURCES test_load.cpp LIBS smc_model smc_control)
smc_add_test(test_validation SOURCES test_validation.cpp LIBS smc_model smc_control)
smc_add_test(test_reference_table SOURCES test_reference_table.cpp LIBS smc_model smc_control)
smc_add_test(test_closed_loop SOURCES test_closed_loop.cpp LIBS smc_model smc_control)
smc_add_test(test_scenario_io SOURCES test_scenario_io.cpp LIBS smc_model smc_control)
target_compile_definitions(test_scenario_io PRIVATE SMC_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios")
smc_add_test(test_fast_paths SOURCES test_fast_paths.cpp LIBS smc_model smc_control Eigen3::Eigen)
set_tests_properties(test_fast_paths PROPERTIES LABELS threaded)  # one case runs on a new thread
smc_add_test(test_embedded_plant SOURCES test_embedded_plant.cpp LIBS smc_model smc_control Eigen3::Eigen)
target_include_directories(test_embedded_plant PRIVATE ${PROJECT_SOURCE_DIR})
# The on-target build of the plant: cross-compiled for a Cortex-M4F when the compiler is installed.
find_program(SMC_ARM_GXX arm-none-eabi-g++)
find_program(SMC_ARM_NM arm-none-eabi-nm)
find_program(SMC_ARM_SIZE arm-none-eabi-size)
if(SMC_ARM_GXX AND SMC_ARM_NM AND SMC_ARM_SIZE)
  add_test(NAME test_embedded_plant_cortex_m4
           COMMAND ${CMAKE_COMMAND} -DGXX=${SMC_ARM_GXX} -DNM=${SMC_ARM_NM} -DSIZE=${SMC_ARM_SIZE}
                   -DSRC_DIR=${PROJECT_SOURCE_DIR} -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/embedded_probe
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/embedded_probe/embedded_probe.cmake)
  set_tests_properties(test_embedded_plant_cortex_m4 PROPERTIES TIMEOUT 120)
endif()
smc_add_test(test_input_limits SOURCES test_input_limits.cpp LIBS smc_model smc_control)
smc_add_test(test_torque_constant SOURCES test_torque_constant.cpp LIBS smc_model smc_control)
# Tuning (issue 12, section 3): CMA-ES and the worker pool, the spec and a small tuning; both use threads.
smc_add_test(test_cmaes SOURCES test_cmaes.cpp LIBS smc_model smc_control)
smc_add_test(test_tune SOURCES test_tune.cpp LIBS smc_model smc_control nlohmann_json::nlohmann_json)
target_compile_definitions(test_tune PRIVATE SMC_TUNES_DIR="${PROJECT_SOURCE_DIR}/resources/tunes")
set_tests_properties(test_cmaes test_tune PROPERTIES LABELS threaded)
smc_add_test(test_sweep_spec SOURCES test_sweep_spec.cpp LIBS smc_model smc_control nlohmann_json::nlohmann_json)
target_compile_definitions(test_sweep_spec PRIVATE SMC_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios"
                           SMC_SWEEPS_DIR="${PROJECT_SOURCE_DIR}/resources/sweeps")
smc_add_test(test_spectrum SOURCES test_spectrum.cpp LIBS smc_model)
smc_add_test(test_step_metrics SOURCES test_step_metrics.cpp LIBS smc_model smc_control)
smc_add_test(test_freq_response SOURCES test_freq_response.cpp LIBS smc_model smc_control)
