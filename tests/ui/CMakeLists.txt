# ui: the workbench GUI driven headless (QT_QPA_PLATFORM=offscreen), and its lock-free ring.
set(SMC_UI_TEST_LIBS smc_ui Qt6::Widgets QCustomPlotQt6::QCustomPlotQt6 smc_model smc_control PkgConfig::MATIO)
smc_add_test(test_ui_spsc_ring SOURCES test_spsc_ring.cpp LIBS smc_ui)
smc_add_test(test_ui_workbench SOURCES test_workbench.cpp LIBS ${SMC_UI_TEST_LIBS})
smc_add_xvfb_test(test_ui_workbench)
smc_add_test(test_ui_workbench_screenshot SOURCES test_workbench_screenshot.cpp LIBS ${SMC_UI_TEST_LIBS})
smc_add_xvfb_test(test_ui_workbench_screenshot)
smc_add_test(test_ui_workbench_ux SOURCES test_workbench_ux.cpp LIBS ${SMC_UI_TEST_LIBS})
smc_add_xvfb_test(test_ui_workbench_ux)
# Issue 13, the views: live edits redraw only the live run, small multiples, the 1366x768 layout.
smc_add_test(test_ui_workbench_views SOURCES test_workbench_views.cpp LIBS ${SMC_UI_TEST_LIBS})
# One sample path (issue 14): sources through the RunFeed; recordings opened as runs.
smc_add_test(test_ui_run_feed SOURCES test_run_feed.cpp LIBS ${SMC_UI_TEST_LIBS} smc_hardware)
smc_add_test(test_ui_decimation SOURCES test_decimation.cpp LIBS ${SMC_UI_TEST_LIBS})
# LABEL threaded: the tests whose code runs on more than one thread (the SPSC ring, the simulation
# worker, the panel's link thread); scripts/test runs them under ThreadSanitizer (preset tsan).
set_tests_properties(test_ui_spsc_ring test_ui_workbench test_ui_workbench_screenshot test_ui_workbench_ux
                     test_ui_workbench_views PROPERTIES LABELS threaded)
# The Target dock: the telemetry -> Sample mapping, and the panel against smc-target over TCP.
smc_add_test(test_ui_telemetry_samples SOURCES test_telemetry_samples.cpp LIBS smc_ui smc_hardware smc_model)
smc_add_test(test_ui_session_hardware SOURCES test_session_hardware.cpp LIBS ${SMC_UI_TEST_LIBS})
set_tests_properties(test_ui_session_hardware PROPERTIES LABELS threaded)
# The Execution group (the target's STATS), alone and in the panel against a fake target.
smc_add_test(test_ui_target_stats_view SOURCES test_target_stats_view.cpp LIBS ${SMC_UI_TEST_LIBS} smc_hardware smc_protocol Qt6::Network)
set_tests_properties(test_ui_target_stats_view PROPERTIES LABELS threaded)
if(TARGET smc-target)
  smc_add_test(test_ui_target_panel SOURCES test_target_panel.cpp LIBS ${SMC_UI_TEST_LIBS} smc_hardware Qt6::Network)
  target_compile_definitions(test_ui_target_panel PRIVATE SMC_TARGET_EXE="$<TARGET_FILE:smc-target>"
                             SMC_PAPER_SCENARIO="${PROJECT_SOURCE_DIR}/resources/scenarios/paper.json")
  add_dependencies(test_ui_target_panel smc-target)
  # A real-time run against a process: keep it off the other link tests' CPU.
  set_tests_properties(test_ui_target_panel PROPERTIES RUN_SERIAL TRUE LABELS threaded)
  # The Identify dock on the connected smc-target (issue 11 section 4).
  smc_add_test(test_ui_target_ident SOURCES test_target_ident.cpp LIBS ${SMC_UI_TEST_LIBS} smc_identify smc_hardware)
  target_compile_definitions(test_ui_target_ident PRIVATE SMC_TARGET_EXE="$<TARGET_FILE:smc-target>"
                             SMC_PAPER_SCENARIO="${PROJECT_SOURCE_DIR}/resources/scenarios/paper.json")
  add_dependencies(test_ui_target_ident smc-target)
  set_tests_properties(test_ui_target_ident PROPERTIES RUN_SERIAL TRUE LABELS threaded)
endif()
# The workbench against the firmware on the emulated MCU (scripts/qemu-target).
smc_add_test(test_ui_target_panel_firmware SOURCES test_target_panel_firmware.cpp
             LIBS ${SMC_UI_TEST_LIBS} smc_hardware smc_protocol Qt6::Network)
target_compile_definitions(test_ui_target_panel_firmware PRIVATE
  SMC_QEMU_TARGET_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/qemu-target" SMC_FIRMWARE_ELF="${SMC_FIRMWARE_ELF}")
add_dependencies(test_ui_target_panel_firmware smc_firmware)
set_tests_properties(test_ui_target_panel_firmware PROPERTIES LABELS "firmware;qemu" TIMEOUT 120 RUN_SERIAL TRUE)
# Hostile session files: refused by name, never an abort (issue 10).
smc_add_test(test_ui_session_files SOURCES test_session_files.cpp LIBS ${SMC_UI_TEST_LIBS})
# Compact session files (issue 14): binary run data, version-1 files still open, corrupt ones refused.
smc_add_test(test_ui_session_compact SOURCES test_session_compact.cpp
             LIBS ${SMC_UI_TEST_LIBS} nlohmann_json::nlohmann_json)
target_compile_definitions(test_ui_session_compact PRIVATE
  SMC_SESSION_V1_FILE="${CMAKE_CURRENT_SOURCE_DIR}/data/session-v1.smcsession")
# The analysis (issue 13): Spectrum dock, display units, step metrics in the table, Help menu.
smc_add_test(test_ui_analysis SOURCES test_analysis.cpp LIBS ${SMC_UI_TEST_LIBS})
target_compile_definitions(test_ui_analysis PRIVATE SMC_VERSION="${PROJECT_VERSION}")
set_tests_properties(test_ui_analysis PROPERTIES LABELS threaded)  # the spectrum on the thread pool
# The Frequency response dock (issue 13): Run, the Bode plots, the table equal to model::analyse_samples.
smc_add_test(test_ui_freq_response_dock SOURCES test_freq_response_dock.cpp LIBS ${SMC_UI_TEST_LIBS})
set_tests_properties(test_ui_freq_response_dock PROPERTIES LABELS threaded)  # the simulation and analysis threads
# The Sweep dock (issue 12 section 4): sweeps run on worker threads, their plots, cancel, points as runs.
smc_add_test(test_ui_sweep_dock SOURCES test_sweep_dock.cpp LIBS ${SMC_UI_TEST_LIBS} nlohmann_json::nlohmann_json)
set_tests_properties(test_ui_sweep_dock PROPERTIES LABELS threaded)
# The Tune panel (issue 12 section 4): a tuning on worker threads, its live curve, apply to the editor.
smc_add_test(test_ui_tune_dock SOURCES test_tune_dock.cpp LIBS ${SMC_UI_TEST_LIBS} nlohmann_json::nlohmann_json)
set_tests_properties(test_ui_tune_dock PROPERTIES LABELS threaded)
# The Identify dock (issue 11 section 4): the tests and the fit on its worker thread, a hidden machine
# recovered, Accept and Tune on this model, folders of recordings and their errors.
smc_add_test(test_ui_ident_dock SOURCES test_ident_dock.cpp LIBS ${SMC_UI_TEST_LIBS} smc_identify)
set_tests_properties(test_ui_ident_dock PROPERTIES LABELS threaded)
