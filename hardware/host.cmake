# The host side of the link: transports (QSerialPort, QTcpSocket), the connection state machine,
# the byte inspector and the crash-safe recorder. Qt Core/Network/SerialPort; no GUI.
add_library(smc_hardware STATIC
  link_endpoint.cpp
  transport.cpp
  byte_inspector.cpp
  telemetry_recorder.cpp
  target_link.cpp
  target_link_ops.cpp
  target_link_runs.cpp
  target_stats.cpp
  link_thread.cpp
)
set_target_properties(smc_hardware PROPERTIES AUTOMOC ON)
target_include_directories(smc_hardware PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(smc_hardware PRIVATE smc_protocol smc_control Qt6::Core Qt6::Network Qt6::SerialPort smc_warnings)
