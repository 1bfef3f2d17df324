# The target side: the session logic against a fake backend (test_target_session, test_target_run), and the virtual
# target smc-target as a process over TCP and a pty (test_smc_target). Included by CMakeLists.txt here.
smc_add_test(test_target_session SOURCES test_target_session.cpp LIBS smc_target_core smc_protocol smc_control)
smc_add_test(test_target_run SOURCES test_target_run.cpp LIBS smc_target_core smc_protocol smc_control)
# The triggered capture (hardware/target/capture.h) through the session.
smc_add_test(test_target_capture SOURCES test_target_capture.cpp LIBS smc_target_core smc_protocol smc_control)
smc_add_test(test_target_run_end SOURCES test_target_run_end.cpp LIBS smc_target_core smc_protocol smc_control)
smc_add_test(test_smc_target SOURCES test_smc_target.cpp LIBS Qt6::Core smc_protocol smc_model smc_control)
target_compile_definitions(test_smc_target PRIVATE SMC_TARGET_PATH="$<TARGET_FILE:smc-target>")
add_dependencies(test_smc_target smc-target)
set_tests_properties(test_smc_target PROPERTIES TIMEOUT 300)
smc_add_test(test_target_pil SOURCES test_target_pil.cpp LIBS smc_target_core smc_protocol smc_control)
smc_add_test(test_smc_target_queues SOURCES test_smc_target_queues.cpp LIBS Qt6::Core smc_protocol smc_model smc_control)
target_compile_definitions(test_smc_target_queues PRIVATE SMC_TARGET_PATH="$<TARGET_FILE:smc-target>")
add_dependencies(test_smc_target_queues smc-target)
set_tests_properties(test_smc_target_queues PROPERTIES TIMEOUT 120)
# Security of the link: authentication, STOP, latched faults (needs the libsodium crypto).
smc_add_test(test_target_auth SOURCES test_target_auth.cpp LIBS smc_target_core smc_key_auth smc_protocol smc_control)
smc_add_test(test_smc_target_security SOURCES test_smc_target_security.cpp LIBS Qt6::Core smc_key_auth smc_protocol smc_model smc_control)
target_compile_definitions(test_smc_target_security PRIVATE SMC_TARGET_PATH="$<TARGET_FILE:smc-target>")
add_dependencies(test_smc_target_security smc-target)
set_tests_properties(test_smc_target_security PROPERTIES TIMEOUT 120)
