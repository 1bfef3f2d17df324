# The firmware (hardware/firmware, built by cmake/firmware.cmake): the no-heap link checks proven by
# probes that must fail to link, and the firmware booted under QEMU speaking the protocol
# (test_firmware_qemu, test_firmware_runs). Label "firmware" for all, "qemu" for the emulator tests (run
# serially: QEMU keeps a core busy, and the link tests next to it are real-time): ctest -L qemu.
# Included by CMakeLists.txt here.
find_program(SMC_QEMU_SYSTEM_ARM qemu-system-arm)
if(NOT SMC_QEMU_SYSTEM_ARM)
  message(FATAL_ERROR "The firmware tests boot the firmware in QEMU: install the Debian package "
                      "qemu-system-arm (scripts/deps.sh installs it), or configure with -DSMC_BUILD_TESTS=OFF")
endif()

# Each probe links the firmware plus one file of hardware/firmware/probe/ in the firmware's own build
# tree (the target code is compiled already; only the probe and the link are new). They share that
# tree, so they run one at a time (RESOURCE_LOCK), after the firmware is built.
set(probes
  "clean|"
  "malloc|undefined reference to .__wrap_malloc'"
  "new|undefined reference to .__wrap__Znwj'"
  "snprintf|undefined reference to .__wrap_snprintf'"
  "own_malloc|links heap or printf symbols .no_heap.cmake.:.*[:,] malloc ")
foreach(entry IN LISTS probes)
  string(REPLACE "|" ";" entry "${entry}")
  list(GET entry 0 probe)
  list(GET entry 1 expect)
  add_test(NAME firmware_no_heap_${probe}
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${SMC_FIRMWARE_BUILD_DIR} -DTARGET=smc-firmware-probe-${probe}
                   "-DEXPECT=${expect}" -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware_probe.cmake)
  set_tests_properties(firmware_no_heap_${probe} PROPERTIES LABELS firmware TIMEOUT 300
                       RESOURCE_LOCK smc_firmware_build_tree)
endforeach()

# The firmware's lock-free UART ring, on the host (threads stand in for the interrupt and the main loop).
smc_add_test(test_byte_ring SOURCES test_byte_ring.cpp LIBS Qt6::Core)
target_include_directories(test_byte_ring PRIVATE ${PROJECT_SOURCE_DIR})
set_tests_properties(test_byte_ring PROPERTIES LABELS "firmware;threaded")

smc_add_test(test_firmware_qemu SOURCES test_firmware_qemu.cpp LIBS Qt6::Core smc_protocol smc_model smc_control)
target_compile_definitions(test_firmware_qemu PRIVATE
  SMC_QEMU_TARGET_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/qemu-target" SMC_FIRMWARE_ELF="${SMC_FIRMWARE_ELF}")
add_dependencies(test_firmware_qemu smc_firmware)
set_tests_properties(test_firmware_qemu PROPERTIES LABELS "firmware;qemu" TIMEOUT 60 RUN_SERIAL TRUE)

# The drive on the emulated MCU: an on-target run against the host simulation, the watchdog, a short
# processor-in-the-loop run (the PIL client of smc-link, compiled in).
smc_add_test(test_firmware_runs SOURCES test_firmware_runs.cpp ${PROJECT_SOURCE_DIR}/app/pil_client.cpp
             LIBS Qt6::Core smc_protocol smc_model smc_control)
smc_top_headers(test_firmware_runs app)  # app/pil_client.h
target_compile_definitions(test_firmware_runs PRIVATE
  SMC_QEMU_TARGET_SCRIPT="${PROJECT_SOURCE_DIR}/scripts/qemu-target" SMC_FIRMWARE_ELF="${SMC_FIRMWARE_ELF}")
add_dependencies(test_firmware_runs smc_firmware)
set_tests_properties(test_firmware_runs PROPERTIES LABELS "firmware;qemu" TIMEOUT 120 RUN_SERIAL TRUE)
