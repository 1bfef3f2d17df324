#pragma once
// The message list of the link protocol: the one place that gives each message type its id, name,
// struct, sender and answer. Everything that enumerates messages expands this list: the MsgType enum
// and the codec declarations (messages.h), message_name() and the codec definitions (messages.cpp),
// the dispatch (idl.h: visit_message), the fuzzer's message list and the "Messages" table of
// docs/protocol.md (smc-protocol-doc). Each struct's wire fields are in idl.h (Layout<M>).
//
// X(type id, MsgType enumerator, struct, NAME, sender, answer)
//   sender: host (H->T), target (T->H) or both; answer: what the receiver sends back, "" for none.
#define SMC_PROTOCOL_MESSAGES(X)                                                                 \
  X(0x01, hello, Hello, "HELLO", both, "HELLO")                                                  \
  X(0x02, heartbeat, Heartbeat, "HEARTBEAT", both, "the same HEARTBEAT")                         \
  X(0x03, auth_challenge, AuthChallenge, "AUTH_CHALLENGE", target, "AUTH_RESPONSE (with a key)") \
  X(0x04, auth_response, AuthResponse, "AUTH_RESPONSE", host, "AUTH_RESULT")                     \
  X(0x05, auth_result, AuthResult, "AUTH_RESULT", target, "")                                    \
  X(0x10, param_read, ParamRead, "PARAM_READ", host, "PARAM_VALUE")                              \
  X(0x11, param_write, ParamWrite, "PARAM_WRITE", host, "PARAM_VALUE (read-back)")               \
  X(0x12, param_value, ParamValue, "PARAM_VALUE", target, "")                                    \
  X(0x20, select_controller, SelectController, "SELECT_CONTROLLER", host, "STATUS")              \
  X(0x21, set_reference, SetReference, "SET_REFERENCE", host, "STATUS")                          \
  X(0x22, start_run, StartRun, "START_RUN", host, "STATUS")                                      \
  X(0x23, stop, Stop, "STOP", host, "STATUS")                                                    \
  X(0x24, pil_sensors, PilSensors, "PIL_SENSORS", host, "PIL_COMMAND")                           \
  X(0x25, get_stats, GetStats, "GET_STATS", host, "STATS")                                       \
  X(0x26, clear_fault, ClearFault, "CLEAR_FAULT", host, "STATUS")                                \
  X(0x27, capture_arm, CaptureArm, "CAPTURE_ARM", host, "CAPTURE_STATUS")                        \
  X(0x28, capture_command, CaptureCommand, "CAPTURE_COMMAND", host, "CAPTURE_STATUS")            \
  X(0x30, status, Status, "STATUS", target, "")                                                  \
  X(0x31, stats, TargetStats, "STATS", target, "")                                               \
  X(0x32, run_end, RunEnd, "RUN_END", target, "")                                                \
  X(0x33, capture_status, CaptureStatus, "CAPTURE_STATUS", target, "")                           \
  X(0x40, telemetry_header, TelemetryHeader, "TELEMETRY_HEADER", target, "")                     \
  X(0x41, telemetry, Telemetry, "TELEMETRY", target, "")                                         \
  X(0x42, pil_command, PilCommand, "PIL_COMMAND", target, "")                                    \
  X(0x43, capture_data, CaptureData, "CAPTURE_DATA", target, "")
