# The host side of the link: transports (QSerialPort, QTcpSocket), the connection state machine,
# the byte inspector and the crash-safe recorder. Qt Core/Network/SerialPort; no GUI.
add_library(smc_hardware STATIC
  link_endpoint.cpp
  transport.cpp
  byte_inspector.cpp
  telemetry_recorder.cpp
  target_link.cpp
  target_link_ops.cpp
  target_link_auth.cpp
  target_link_runs.cpp
  target_link_capture.cpp
  target_capture.cpp
  target_stats.cpp
  link_thread.cpp
  ident_session.cpp
)
set_target_properties(smc_hardware PROPERTIES AUTOMOC ON)
smc_layer_library(smc_hardware)
target_link_libraries(smc_hardware PRIVATE nlohmann_json::nlohmann_json Qt6::Core Qt6::Network Qt6::SerialPort smc_warnings)

# The pre-shared key and HMAC-SHA-256 of the link's authentication (protocol/auth.h) on the desktop:
# libsodium (Debian libsodium-dev). No Qt: smc-target links it as well as the host library.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
add_library(smc_key_auth STATIC key_auth.cpp)
smc_layer_library(smc_key_auth)
target_link_libraries(smc_key_auth PRIVATE PkgConfig::SODIUM smc_warnings)
