smc_add_test(test_smc_sim_cli SOURCES test_smc_sim_cli.cpp LIBS Qt6::Core smc_model)
target_compile_definitions(test_smc_sim_cli PRIVATE SMC_SIM_PATH="$<TARGET_FILE:smc-sim>")
add_dependencies(test_smc_sim_cli smc-sim)
smc_add_test(test_smc_sim_run SOURCES test_smc_sim_run.cpp LIBS Qt6::Core smc_model smc_control)
target_compile_definitions(test_smc_sim_run PRIVATE SMC_SIM_PATH="$<TARGET_FILE:smc-sim>"
                           SMC_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios"
                           SMC_VERSION="${PROJECT_VERSION}")
add_dependencies(test_smc_sim_run smc-sim)
# Hostile inputs through every binary that reads scenarios, and a killed run (issue 10).
smc_add_test(test_smc_sim_inputs SOURCES test_smc_sim_inputs.cpp LIBS Qt6::Core)
target_compile_definitions(test_smc_sim_inputs PRIVATE SMC_SIM_PATH="$<TARGET_FILE:smc-sim>"
                           SMC_TARGET_PATH="$<TARGET_FILE:smc-target>" SMC_LINK_PATH="$<TARGET_FILE:smc-link>"
                           SMC_WORKBENCH_PATH="$<TARGET_FILE:smc-workbench>")
add_dependencies(test_smc_sim_inputs smc-sim smc-target smc-link smc-workbench)
# smc-workbench's own command line: the two-word --session, help without a display (issue 13).
smc_add_test(test_workbench_cli SOURCES test_workbench_cli.cpp LIBS Qt6::Core)
target_compile_definitions(test_workbench_cli PRIVATE SMC_WORKBENCH_PATH="$<TARGET_FILE:smc-workbench>"
                           SMC_VERSION="${PROJECT_VERSION}"
                           SMC_PAPER_SCENARIO="${PROJECT_SOURCE_DIR}/resources/scenarios/paper.json")
add_dependencies(test_workbench_cli smc-workbench)
smc_add_xvfb_test(test_workbench_cli)
# smc-sim identify (issue 11): the fit of a perturbed machine, its files, refusals.
smc_add_test(test_smc_sim_identify SOURCES test_smc_sim_identify.cpp LIBS Qt6::Core smc_model smc_control)
target_compile_definitions(test_smc_sim_identify PRIVATE SMC_SIM_PATH="$<TARGET_FILE:smc-sim>")
add_dependencies(test_smc_sim_identify smc-sim)
# smc-sim tune (issue 12, section 3): its files, jobs 1 vs 2, errors, schema --tune. smc-sim runs threads.
smc_add_test(test_smc_sim_tune SOURCES test_smc_sim_tune.cpp LIBS Qt6::Core)
target_compile_definitions(test_smc_sim_tune PRIVATE SMC_SIM_PATH="$<TARGET_FILE:smc-sim>"
                           SMC_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios")
add_dependencies(test_smc_sim_tune smc-sim)
set_tests_properties(test_smc_sim_tune PROPERTIES LABELS threaded)
# Sweeps, shards, merge, resume and the robustness report (issue 12); threads: also under TSan.
smc_add_test(test_smc_sim_sweep SOURCES test_smc_sim_sweep.cpp LIBS Qt6::Core)
target_compile_definitions(test_smc_sim_sweep PRIVATE SMC_SIM_PATH="$<TARGET_FILE:smc-sim>")
add_dependencies(test_smc_sim_sweep smc-sim)
set_tests_properties(test_smc_sim_sweep PROPERTIES LABELS threaded)
# smc-sim's analysis: spectrum and step-response metrics (issue 13).
smc_add_test(test_smc_sim_analysis SOURCES test_smc_sim_analysis.cpp LIBS Qt6::Core)
target_compile_definitions(test_smc_sim_analysis PRIVATE SMC_SIM_PATH="$<TARGET_FILE:smc-sim>")
add_dependencies(test_smc_sim_analysis smc-sim)
# smc-sim freqresp (issue 13): a known lag from a CSV, the paper's current loop, the same numbers as
# model/freq_response in-process, refusals by option name.
smc_add_test(test_smc_sim_freqresp SOURCES test_smc_sim_freqresp.cpp LIBS Qt6::Core smc_model smc_control)
target_compile_definitions(test_smc_sim_freqresp PRIVATE SMC_SIM_PATH="$<TARGET_FILE:smc-sim>")
add_dependencies(test_smc_sim_freqresp smc-sim)
