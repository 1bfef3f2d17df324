# The host side of the link: units without a target, and the driver against smc-target over a
# socat pty pair and over TCP (one source, built twice).
set(SMC_LINK_LIBS smc_hardware smc_model smc_protocol smc_control Qt6::Network Qt6::SerialPort)
smc_add_test(test_link_units SOURCES test_link_units.cpp LIBS ${SMC_LINK_LIBS})
# The run's accounting (RUN_END, t = 0, losses at the start and the end) against a scripted target.
smc_add_test(test_link_runs SOURCES test_link_runs.cpp LIBS ${SMC_LINK_LIBS})
# The figures derived from STATS (load, cost, jitter, stack).
smc_add_test(test_target_stats SOURCES test_target_stats.cpp LIBS smc_hardware smc_protocol)
if(TARGET smc-target)
  foreach(kind pty tcp)
    smc_add_test(test_link_${kind} SOURCES test_link.cpp LIBS ${SMC_LINK_LIBS})
    target_compile_definitions(test_link_${kind} PRIVATE SMC_TARGET_EXE="$<TARGET_FILE:smc-target>"
                               SMC_PAPER_SCENARIO="${PROJECT_SOURCE_DIR}/resources/scenarios/paper.json")
    add_dependencies(test_link_${kind} smc-target)
  endforeach()
  target_compile_definitions(test_link_tcp PRIVATE SMC_LINK_TCP=1)
  # The triggered capture end to end (the link's API, smc-target's capture), over both links.
  foreach(kind pty tcp)
    smc_add_test(test_capture_${kind} SOURCES test_capture_link.cpp LIBS ${SMC_LINK_LIBS})
    target_compile_definitions(test_capture_${kind} PRIVATE SMC_TARGET_EXE="$<TARGET_FILE:smc-target>"
                               SMC_PAPER_SCENARIO="${PROJECT_SOURCE_DIR}/resources/scenarios/paper.json")
    add_dependencies(test_capture_${kind} smc-target)
  endforeach()
  target_compile_definitions(test_capture_tcp PRIVATE SMC_LINK_TCP=1)
  smc_add_test(test_smc_link SOURCES test_smc_link.cpp LIBS ${SMC_LINK_LIBS})
  target_compile_definitions(test_smc_link PRIVATE SMC_TARGET_EXE="$<TARGET_FILE:smc-target>" SMC_LINK_EXE="$<TARGET_FILE:smc-link>"
                             SMC_PAPER_SCENARIO="${PROJECT_SOURCE_DIR}/resources/scenarios/paper.json")
  add_dependencies(test_smc_link smc-target smc-link)
  # Identification over the link (issue 11): smc-link identify against a hidden machine, then smc-sim identify.
  smc_add_test(test_link_identify SOURCES test_link_identify.cpp LIBS ${SMC_LINK_LIBS})
  target_compile_definitions(test_link_identify PRIVATE SMC_TARGET_EXE="$<TARGET_FILE:smc-target>"
                             SMC_LINK_EXE="$<TARGET_FILE:smc-link>" SMC_SIM_EXE="$<TARGET_FILE:smc-sim>"
                             SMC_PAPER_SCENARIO="${PROJECT_SOURCE_DIR}/resources/scenarios/paper.json")
  add_dependencies(test_link_identify smc-target smc-link smc-sim)
  # Real-time runs against a process: keep them off each other's CPU.
  set_tests_properties(test_link_pty test_link_tcp test_smc_link test_link_identify test_capture_pty test_capture_tcp
                       PROPERTIES RUN_SERIAL TRUE)
endif()
