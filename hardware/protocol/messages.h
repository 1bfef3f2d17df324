#pragma once
// The typed messages of the link protocol (docs/protocol.md, "Messages"): fixed-size structs, each
// with its type id (M::kType), serialised field by field in little-endian order (wire.h). The list of
// messages is message_list.h, the fields each puts on the wire in order are its Layout in idl.h.
//
//   encode_message(m, out) -> frame size (0 if m is not a valid message or out is too small)
//   decode_message(frame, m) -> ok | wrong_type | malformed (short, trailing bytes, bad field)
// A message that encodes also decodes to an equal struct, and vice versa (the fuzzer checks this).
// H->T: host to target, T->H: target to host.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "control/controller_params.h"
#include "control/reference.h"
#include "hardware/protocol/frame.h"
#include "hardware/protocol/message_list.h"
#include "hardware/protocol/params.h"
#include "hardware/protocol/wire.h"

namespace smc::protocol {

/// 2: START_RUN carries a run mode; PIL_SENSORS / PIL_COMMAND (processor-in-the-loop) and
/// GET_STATS / STATS (the target's execution profile) are new.
/// 3: RUN_END (each run's accounting: first/last sample tick, samples, frames), repeated after
/// heartbeat echoes; a STATUS busy answering START_RUN during a run carries that run's first tick;
/// AUTH_CHALLENGE / AUTH_RESPONSE / AUTH_RESULT (auth.h), CLEAR_FAULT, the faults travel_limit and
/// run_length, the result unauthenticated; STOP is accepted in every state and no longer clears a fault.
/// 4 (issue 13): triggered capture on the target: CAPTURE_ARM / CAPTURE_COMMAND / CAPTURE_STATUS /
/// CAPTURE_DATA (capture.h); the parameter table excite (4): the drive's chirp/PRBS injection.
/// 5 (issue 11): the parameter table ident (3): an identification test (control/ident_sequence.h)
/// that a run with ident.test set runs in place of the reference and the position controller, ending
/// by itself.
/// 6 (issue 11, commissioning): the ident table's rows commission, cm_* (ident.commission: the offsets
/// and rotate tests); the drive table's rows i_offset_a_A, i_offset_b_A, encoder_direction,
/// encoder_lines, phase_order (what the drive believes of its installation).
inline constexpr std::uint16_t kProtocolVersion = 6;
inline constexpr std::size_t kFirmwareIdMax = 31;
inline constexpr std::size_t kMaxChannels = 32;
inline constexpr std::size_t kChannelNameMax = 15;
inline constexpr std::size_t kChannelUnitMax = 7;
inline constexpr std::size_t kTelemetryFixedBytes = 16;  ///< sequence, tick, decimation, counts
inline constexpr std::size_t kMaxTelemetryValues = (kMaxPayload - kTelemetryFixedBytes) / 4;  ///< 252

/// Samples of `channels` channels that fit one TELEMETRY frame (12 channels: 21).
constexpr std::size_t max_samples_per_frame(std::size_t channels) noexcept {
  return channels == 0 || channels > kMaxChannels
             ? 0
             : std::min<std::size_t>(255, kMaxTelemetryValues / channels);
}

// The message types, from the message list (message_list.h).
enum class MsgType : std::uint8_t {
#define SMC_X(id, enumerator, S, name, sender, answer) enumerator = id,
  SMC_PROTOCOL_MESSAGES(SMC_X)
#undef SMC_X
};

/// "HELLO", "HEARTBEAT", ... ("?" for a byte that is no message type).
const char* message_name(std::uint8_t type) noexcept;

enum class Role : std::uint8_t { host = 0, target = 1 };

struct Hello {
  static constexpr MsgType kType = MsgType::hello;
  std::uint16_t protocol_version = kProtocolVersion;
  Role role = Role::host;
  std::uint32_t schema_hash = 0;            ///< schema_hash() of the sender
  std::uint32_t tick_Hz = 0;                ///< target: rate of its tick counter; host: 0
  std::uint16_t max_payload = kMaxPayload;  ///< the largest payload the sender accepts
  FixedString<kFirmwareIdMax> firmware_id;  ///< e.g. "smc-target 0.2.0"
  friend bool operator==(const Hello&, const Hello&) = default;
};

enum class HandshakeResult : std::uint8_t {
  ok,
  version_mismatch,
  schema_mismatch,
  same_role,
  payload_too_small
};
/// Whether `mine` may talk to `theirs`: same version and schema hash, opposite roles, and each side
/// accepting kMaxPayload. Anything but ok: do not run.
HandshakeResult check_hello(const Hello& mine, const Hello& theirs) noexcept;
const char* describe(HandshakeResult result) noexcept;

struct Heartbeat {
  static constexpr MsgType kType = MsgType::heartbeat;
  std::uint32_t counter = 0;  ///< chosen by the host, echoed by the target (round-trip time)
  friend bool operator==(const Heartbeat&, const Heartbeat&) = default;
};

struct ParamRead {
  static constexpr MsgType kType = MsgType::param_read;
  ParamId id;
  friend bool operator==(const ParamRead&, const ParamRead&) = default;
};

struct ParamWrite {
  static constexpr MsgType kType = MsgType::param_write;
  ParamId id;
  double value = 0.0;
  friend bool operator==(const ParamWrite&, const ParamWrite&) = default;
};

struct ParamValue {
  static constexpr MsgType kType = MsgType::param_value;
  ParamId id;
  ParamStatus status = ParamStatus::ok;
  double value = 0.0;  ///< what the target holds now (after a refused write: the unchanged value)
  friend bool operator==(const ParamValue&, const ParamValue&) = default;
};

struct SelectController {
  static constexpr MsgType kType = MsgType::select_controller;
  control::ControllerKind kind = control::ControllerKind::hosm;
  friend bool operator==(const SelectController&, const SelectController&) = default;
};

/// All reference parameters at once, in reference_param_table() order (applied together).
struct SetReference {
  static constexpr MsgType kType = MsgType::set_reference;
  control::ReferenceParams params{};
  friend bool operator==(const SetReference& a, const SetReference& b) noexcept;
};

/// How a run gets its sensor readings: from the target's own plant (smc-target's simulation, the
/// firmware's on-target plant, or a real machine), or from the host, one PIL_SENSORS per drive tick.
enum class RunMode : std::uint8_t { own_plant = 0, pil = 1 };
inline constexpr std::uint8_t kRunModeCount = 2;

struct StartRun {
  static constexpr MsgType kType = MsgType::start_run;
  std::uint16_t decimation = 1;        ///< control ticks per telemetry sample, >= 1
  std::uint8_t samples_per_frame = 0;  ///< 0: as many as fit one frame
  std::uint32_t duration_ticks = 0;    ///< 0: until STOP (own_plant only; a PIL run ends by STOP)
  RunMode mode = RunMode::own_plant;
  friend bool operator==(const StartRun&, const StartRun&) = default;
};

/// Processor-in-the-loop, host -> target: the readings for one drive tick (a current-loop period),
/// from the host's plant. `step` counts the run's PIL steps from 0 and is echoed.
struct PilSensors {
  static constexpr MsgType kType = MsgType::pil_sensors;
  std::uint32_t step = 0;
  float i_ds_A = 0, i_qs_A = 0;  ///< stator currents, stationary frame
  float theta_rad = 0;           ///< measured mechanical angle
  float omega_rad_per_s = 0;     ///< measured mechanical speed
  float v_dc_V = 0;
  friend bool operator==(const PilSensors&, const PilSensors&) = default;
};

enum PilFlags : std::uint8_t {
  kPilCurrentLimited = 1u << 0,  ///< i*_qse at the current limit
  kPilVoltageLimited = 1u << 1,  ///< the current loop at the voltage circle
  kPilPositionTick = 1u << 2,    ///< the position controller ran in this step
  kPilTripped = 1u << 3,         ///< the drive's watchdog tripped: the command is zero, the run ends
};
inline constexpr std::uint8_t kPilFlagsMask = 0x0F;

/// Processor-in-the-loop, target -> host: the drive's result for one step.
struct PilCommand {
  static constexpr MsgType kType = MsgType::pil_command;
  std::uint32_t step = 0;          ///< the PIL_SENSORS step this answers
  float v_ds_V = 0, v_qs_V = 0;    ///< voltage command, stationary frame
  float i_qse_ref_A = 0;           ///< the position controller's command
  float s_rad_per_s = 0;           ///< its sliding variable
  float i_qse_A = 0, i_dse_A = 0;  ///< measured currents in the drive's synchronous frame
  float v_dse_V = 0, v_qse_V = 0;  ///< the voltage command in the synchronous frame
  std::uint8_t flags = 0;          ///< PilFlags
  friend bool operator==(const PilCommand&, const PilCommand&) = default;
};

struct GetStats {
  static constexpr MsgType kType = MsgType::get_stats;
  friend bool operator==(const GetStats&, const GetStats&) = default;
};

/// The target's execution profile, as drives report it: control-interrupt cost, load, jitter,
/// overruns and stack. Cycle counts are of the target's cycle counter at clock_Hz (under QEMU's
/// -icount: instructions, not cycles). A field a target cannot measure is 0.
struct TargetStats {
  static constexpr MsgType kType = MsgType::stats;
  std::uint32_t clock_Hz = 0;           ///< rate of the cycle counter
  std::uint32_t control_Hz = 0;         ///< rate of the control interrupt (the drive's tick)
  std::uint64_t control_ticks = 0;      ///< control interrupts since start
  std::uint32_t overruns = 0;           ///< interrupts that did not finish before the next was due
  std::uint32_t cycles_last = 0;        ///< cost of the last control interrupt
  std::uint32_t cycles_max = 0;         ///< largest cost since start (or the last GET_STATS reset)
  std::uint32_t cycles_mean = 0;        ///< mean cost over the last 1024 interrupts
  std::uint32_t jitter_max_cycles = 0;  ///< largest lateness of an interrupt's start
  std::uint32_t stack_used_bytes = 0;   ///< high-water mark of the stack
  std::uint32_t stack_size_bytes = 0;
  std::uint32_t telemetry_dropped = 0;  ///< TELEMETRY frames the link's queue dropped
  friend bool operator==(const TargetStats&, const TargetStats&) = default;
};

struct Stop {
  static constexpr MsgType kType = MsgType::stop;
  friend bool operator==(const Stop&, const Stop&) = default;
};

/// Acknowledges a latched fault (faulted -> idle); STOP does not.
struct ClearFault {
  static constexpr MsgType kType = MsgType::clear_fault;
  friend bool operator==(const ClearFault&, const ClearFault&) = default;
};

enum class TargetState : std::uint8_t { idle = 0, running = 1, faulted = 2 };
enum class FaultCode : std::uint8_t {
  none = 0,
  heartbeat_timeout = 1,  ///< no heartbeat for the watchdog time during a run: torque ramped to zero
  overcurrent = 2,
  overspeed = 3,
  non_finite_state = 4,    ///< a NaN or infinity in the control or plant state
  invalid_parameters = 5,  ///< the parameter set failed the target's own check at start
  internal = 6,
  travel_limit = 7,  ///< the measured angle left the target's travel range
  run_length = 8,    ///< the run exceeded the target's maximum run length
};
enum class CommandResult : std::uint8_t {
  ok = 0,
  invalid_value = 1,    ///< a field out of range (e.g. a reference parameter)
  busy = 2,             ///< not allowed in the current state (e.g. START_RUN while running)
  faulted = 3,          ///< the target is faulted; CLEAR_FAULT acknowledges the fault
  not_ready = 4,        ///< no successful HELLO yet
  unknown_message = 5,  ///< `answers` holds a type the target does not know
  malformed = 6,        ///< the payload did not decode
  unauthenticated = 7,  ///< the session must authenticate first (auth.h)
};
inline constexpr std::uint8_t kFaultCodeCount = 9;
inline constexpr std::uint8_t kCommandResultCount = 8;
const char* describe(TargetState state) noexcept;
const char* describe(FaultCode fault) noexcept;
const char* describe(CommandResult result) noexcept;

struct Status {
  static constexpr MsgType kType = MsgType::status;
  TargetState state = TargetState::idle;
  FaultCode fault = FaultCode::none;
  std::uint8_t answers = 0;  ///< the type byte of the command this answers; 0: unsolicited
  CommandResult result = CommandResult::ok;
  control::ControllerKind controller = control::ControllerKind::hosm;
  std::uint64_t tick = 0;  ///< the target's tick counter when sent
  friend bool operator==(const Status&, const Status&) = default;
};

/// The end of a run and what the host needs to count every sample of it (unsolicited, sent after the
/// run's last TELEMETRY and its end STATUS, then again after each of the next HEARTBEAT echoes,
/// up to kRunEndRepeats times, until the next START_RUN). Samples are at first_tick + i * decimation,
/// i < samples, so last_tick = first_tick + (samples - 1) * decimation; no sample: last = first.
struct RunEnd {
  static constexpr MsgType kType = MsgType::run_end;
  std::uint32_t run = 0;         ///< the target's run number (1, 2, ... since its start)
  std::uint64_t first_tick = 0;  ///< tick of the run's first sample (the START_RUN answer's tick)
  std::uint64_t last_tick = 0;   ///< tick of its last sample
  std::uint16_t decimation = 1;  ///< >= 1
  std::uint64_t samples = 0;     ///< samples taken into TELEMETRY frames (sent or dropped)
  std::uint32_t frames = 0;      ///< TELEMETRY frames of the run (sent or dropped): sequences 0 .. frames-1
  TargetState state = TargetState::idle;  ///< after the run: idle (fault none) or faulted
  FaultCode fault = FaultCode::none;
  friend bool operator==(const RunEnd&, const RunEnd&) = default;
};
/// How many times the target repeats RUN_END (after HEARTBEAT echoes) beyond the first copy.
inline constexpr std::uint8_t kRunEndRepeats = 25;

struct TelemetryChannel {
  FixedString<kChannelNameMax> name;  ///< non-empty, e.g. "theta_err"
  FixedString<kChannelUnitMax> unit;  ///< e.g. "rad/s", "-" for none
  float scale = 1.0f;                 ///< physical value = wire value * scale (finite, non-zero)
  friend bool operator==(const TelemetryChannel&, const TelemetryChannel&) = default;
};

struct TelemetryHeader {
  static constexpr MsgType kType = MsgType::telemetry_header;
  std::uint8_t channel_count = 0;  ///< 1 .. kMaxChannels
  std::array<TelemetryChannel, kMaxChannels> channels{};
  friend bool operator==(const TelemetryHeader& a, const TelemetryHeader& b) noexcept;
};

struct Telemetry {
  static constexpr MsgType kType = MsgType::telemetry;
  std::uint32_t sequence = 0;      ///< +1 per TELEMETRY frame of a run, from 0, wrapping
  std::uint64_t tick = 0;          ///< target tick of the first sample; sample i at tick + i * decimation
  std::uint16_t decimation = 1;    ///< ticks between samples, >= 1
  std::uint8_t channel_count = 0;  ///< 1 .. kMaxChannels, as in the TELEMETRY_HEADER
  std::uint8_t sample_count = 0;   ///< >= 1, channel_count * sample_count <= kMaxTelemetryValues
  std::array<float, kMaxTelemetryValues> values{};  ///< sample-major: values[i * channel_count + c]

  float value(std::size_t sample, std::size_t channel) const noexcept {
    return values[sample * channel_count + channel];
  }
  /// Compares the used values bit for bit (so NaN == NaN here).
  friend bool operator==(const Telemetry& a, const Telemetry& b) noexcept;
};

// The payload codecs, one overload per message of the list (defined in messages.cpp from the field
// lists of idl.h). write_payload fails the writer for a struct the protocol does not allow;
// read_payload fails the reader for a payload it does not allow.
#define SMC_X(id, enumerator, S, name, sender, answer) \
  struct S;                                            \
  void write_payload(Writer& w, const S& m) noexcept;  \
  void read_payload(Reader& r, S& m) noexcept;
SMC_PROTOCOL_MESSAGES(SMC_X)
#undef SMC_X

/// Writes the complete frame of `m` into `out`; returns its size, 0 if `m` is invalid or `out` is
/// too small (kMaxFrameSize always suffices).
template <typename M>
std::size_t encode_message(const M& m, std::span<std::uint8_t> out) noexcept {
  if (out.size() < kFrameOverhead) return 0;
  Writer w(out.subspan(kHeaderSize, std::min(out.size() - kFrameOverhead, kMaxPayload)));
  write_payload(w, m);
  return w.ok() ? finish_frame(static_cast<std::uint8_t>(M::kType), w.size(), out) : 0;
}

enum class DecodeStatus : std::uint8_t { ok, wrong_type, malformed };

/// Decodes `frame` into `m`. On anything but ok, `m` holds unspecified (but valid) values.
template <typename M>
DecodeStatus decode_message(const Frame& frame, M& m) noexcept {
  if (frame.type != static_cast<std::uint8_t>(M::kType)) return DecodeStatus::wrong_type;
  Reader r(frame.payload);
  read_payload(r, m);
  return r.ok() && r.remaining() == 0 ? DecodeStatus::ok : DecodeStatus::malformed;
}

}  // namespace smc::protocol
