# hardware: the link to a target (issue 5). protocol/ is the Qt-free, allocation-free library shared
# with the targets; the host side (transports, connection state machine) will build on it here.
add_subdirectory(protocol)
add_library(smc_hardware INTERFACE)
target_link_libraries(smc_hardware INTERFACE smc_protocol)
