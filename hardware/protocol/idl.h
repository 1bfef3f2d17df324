#pragma once
// The interface description of the link protocol: with the message list (message_list.h) the one
// place that says what travels on the wire. From it come
//   - the codecs: every message's payload is its Layout<M>::fields in order (messages.cpp; the three
//     variable-length messages write their tail by hand after the fixed fields);
//   - the enum ranges the decoders enforce (EnumInfo<E>::count: any other byte is malformed);
//   - the dispatch: visit_message(type, f) calls f(std::type_identity<M>) for the message of a type
//     byte, so a receiver that handles "every M it accepts" is checked by the compiler;
//   - the fuzzer's message list (for_each_message) and the tables of docs/protocol.md, which
//     smc-protocol-doc prints and the ctest protocol_doc compares with the document.
// Target code (compiled into the firmware): constexpr tables only, no heap, no exceptions, no RTTI.
#include <array>
#include <cstddef>
#include <cstdint>
#include <tuple>
#include <type_traits>

#include "control/controller_params.h"
#include "hardware/protocol/auth.h"
#include "hardware/protocol/capture.h"
#include "hardware/protocol/message_list.h"
#include "hardware/protocol/messages.h"
#include "hardware/protocol/params.h"

namespace smc::protocol {

// ---- Messages -------------------------------------------------------------------------------------

/// Who sends a message: the host (H->T), the target (T->H) or both.
enum class Sender : std::uint8_t { host, target, both };

struct MessageInfo {
  std::uint8_t type;
  const char* name;  ///< "HELLO", ...
  Sender sender;
  const char* answer;  ///< what the receiver sends back, "" for none
};

/// Every message, in the list's order (ascending type id).
inline constexpr MessageInfo kMessages[] = {
#define SMC_X(id_, enum_, S_, name_, sender_, answer_) {id_, name_, Sender::sender_, answer_},
    SMC_PROTOCOL_MESSAGES(SMC_X)
#undef SMC_X
};
inline constexpr std::size_t kMessageCount = std::size(kMessages);

/// The list's entry of message struct M.
template <typename M>
struct MessageTraits;
#define SMC_X(id_, enum_, S_, name_, sender_, answer_) \
  template <>                                          \
  struct MessageTraits<S_> {                           \
    static constexpr std::uint8_t type = id_;          \
    static constexpr Sender sender = Sender::sender_;  \
  };
SMC_PROTOCOL_MESSAGES(SMC_X)
#undef SMC_X

// Each struct's kType is its entry's id (a duplicate id fails visit_message's switch below).
#define SMC_X(id_, enum_, S_, name_, sender_, answer_) \
  static_assert(static_cast<std::uint8_t>(S_::kType) == id_ && MsgType::enum_ == S_::kType);
SMC_PROTOCOL_MESSAGES(SMC_X)
#undef SMC_X

template <typename M>
inline constexpr bool kTargetReceives = MessageTraits<M>::sender != Sender::target;
template <typename M>
inline constexpr bool kHostReceives = MessageTraits<M>::sender != Sender::host;

/// Calls f(std::type_identity<M>{}) for the message M whose type id is `type` and returns true; false
/// (f not called) for a byte that is no message type.
template <typename F>
constexpr bool visit_message(std::uint8_t type, F&& f) {
  switch (type) {
#define SMC_X(id_, enum_, S_, name_, sender_, answer_) \
  case id_:                                            \
    f(std::type_identity<S_>{});                       \
    return true;
    SMC_PROTOCOL_MESSAGES(SMC_X)
#undef SMC_X
    default:
      return false;
  }
}

/// Calls f(std::type_identity<M>{}) for every message, in the list's order.
template <typename F>
constexpr void for_each_message(F&& f) {
#define SMC_X(id_, enum_, S_, name_, sender_, answer_) f(std::type_identity<S_>{});
  SMC_PROTOCOL_MESSAGES(SMC_X)
#undef SMC_X
}

// ---- Enums ----------------------------------------------------------------------------------------

/// An enum on the wire: one byte, valid values 0 .. count-1 (any other: malformed). `values` names them
/// in value order (empty for ControllerKind: its names are the schema's, control::controller_name()).
template <typename E>
struct EnumInfo;

#define SMC_ENUM_INFO(E, ...)                               \
  template <>                                               \
  struct EnumInfo<E> {                                      \
    static constexpr const char* name = #E;                 \
    static constexpr const char* values[] = {__VA_ARGS__};  \
    static constexpr std::size_t count = std::size(values); \
  }
SMC_ENUM_INFO(Role, "host", "target");
SMC_ENUM_INFO(ParamStatus, "ok", "unknown_table", "unknown_row", "not_a_number", "below_min", "above_max",
              "not_integer", "busy", "read_only");
SMC_ENUM_INFO(RunMode, "own_plant", "pil");
SMC_ENUM_INFO(TargetState, "idle", "running", "faulted");
SMC_ENUM_INFO(FaultCode, "none", "heartbeat_timeout", "overcurrent", "overspeed", "non_finite_state",
              "invalid_parameters", "internal", "travel_limit", "run_length");
SMC_ENUM_INFO(CommandResult, "ok", "invalid_value", "busy", "faulted", "not_ready", "unknown_message",
              "malformed", "unauthenticated");
SMC_ENUM_INFO(AuthVerdict, "ok", "refused", "no_challenge", "no_key");
SMC_ENUM_INFO(CaptureEdge, "rising", "falling", "either");
SMC_ENUM_INFO(CaptureMode, "single", "normal", "auto");
SMC_ENUM_INFO(CaptureAction, "disarm", "force", "query");
SMC_ENUM_INFO(CaptureState, "idle", "armed", "triggered", "transferring");
SMC_ENUM_INFO(CaptureCause, "none", "level", "forced", "timeout");
#undef SMC_ENUM_INFO
template <>
struct EnumInfo<control::ControllerKind> {
  static constexpr const char* name = "ControllerKind";
  static constexpr std::size_t count = control::kControllerCount;
};

// The enums' own counts (used beside the codec, e.g. by describe()) agree with the description.
static_assert(EnumInfo<ParamStatus>::count == kParamStatusCount);
static_assert(EnumInfo<RunMode>::count == kRunModeCount);
static_assert(EnumInfo<FaultCode>::count == kFaultCodeCount);
static_assert(EnumInfo<CommandResult>::count == kCommandResultCount);
static_assert(EnumInfo<AuthVerdict>::count == kAuthVerdictCount);
static_assert(EnumInfo<CaptureEdge>::count == kCaptureEdgeCount);
static_assert(EnumInfo<CaptureMode>::count == kCaptureModeCount);
static_assert(EnumInfo<CaptureAction>::count == kCaptureActionCount);
static_assert(EnumInfo<CaptureState>::count == kCaptureStateCount);
static_assert(EnumInfo<CaptureCause>::count == kCaptureCauseCount);
static_assert(static_cast<std::size_t>(CaptureCause::timeout) + 1 == kCaptureCauseCount);
static_assert(static_cast<std::size_t>(CaptureState::transferring) + 1 == kCaptureStateCount);
static_assert(static_cast<std::size_t>(FaultCode::run_length) + 1 == EnumInfo<FaultCode>::count);
static_assert(static_cast<std::size_t>(CommandResult::unauthenticated) + 1 == EnumInfo<CommandResult>::count);
static_assert(static_cast<std::size_t>(TargetState::faulted) + 1 == EnumInfo<TargetState>::count);
static_assert(static_cast<std::size_t>(ParamStatus::read_only) + 1 == EnumInfo<ParamStatus>::count);

// ---- Fields ---------------------------------------------------------------------------------------

/// One wire field: its name, the struct member it travels in (whose C++ type gives the wire type:
/// u8/u16/u32/u64, f32/f64, an enum as u8, FixedString as str, a byte array, ParamId as u8 table +
/// u16 row) and its unit ("" for none).
template <typename M, typename T>
struct Field {
  const char* name;
  T M::*member;
  const char* unit;
};
template <typename M, typename T>
constexpr Field<M, T> field(const char* name, T M::*member, const char* unit = "") noexcept {
  return {name, member, unit};
}

/// The payload of message M: `fields` in order, then (when `tail` is not empty) a variable part written
/// by hand in messages.cpp; `rule`: what else the codec refuses (checked there, both directions).
template <typename M>
struct Layout;

template <>
struct Layout<Hello> {
  static constexpr auto fields = std::tuple{
      field("protocol_version", &Hello::protocol_version), field("role", &Hello::role),
      field("schema_hash", &Hello::schema_hash),           field("tick_Hz", &Hello::tick_Hz, "Hz"),
      field("max_payload", &Hello::max_payload, "bytes"),  field("firmware_id", &Hello::firmware_id)};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "host: tick_Hz 0";
};
template <>
struct Layout<Heartbeat> {
  static constexpr auto fields = std::tuple{field("counter", &Heartbeat::counter)};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "";
};
template <>
struct Layout<AuthChallenge> {
  static constexpr auto fields =
      std::tuple{field("flags", &AuthChallenge::flags), field("nonce_T", &AuthChallenge::nonce)};
  static constexpr const char* tail = "";
  static constexpr const char* rule =
      "flags: bit 0 key, bit 1 required, other bits malformed; nonce_T all zero without a key";
};
template <>
struct Layout<AuthResponse> {
  static constexpr auto fields =
      std::tuple{field("nonce_H", &AuthResponse::host_nonce), field("mac_H", &AuthResponse::mac)};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "";
};
template <>
struct Layout<AuthResult> {
  static constexpr auto fields =
      std::tuple{field("verdict", &AuthResult::verdict), field("mac_T", &AuthResult::mac)};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "mac_T all zero unless ok";
};
template <>
struct Layout<ParamRead> {
  static constexpr auto fields = std::tuple{field("id", &ParamRead::id)};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "";
};
template <>
struct Layout<ParamWrite> {
  static constexpr auto fields =
      std::tuple{field("id", &ParamWrite::id), field("value", &ParamWrite::value, "the row's")};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "";
};
template <>
struct Layout<ParamValue> {
  static constexpr auto fields =
      std::tuple{field("id", &ParamValue::id), field("status", &ParamValue::status),
                 field("value", &ParamValue::value, "the row's")};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "value: the one held now";
};
template <>
struct Layout<SelectController> {
  static constexpr auto fields = std::tuple{field("kind", &SelectController::kind)};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "";
};
template <>
struct Layout<SetReference> {
  static constexpr auto fields = std::tuple{};
  static constexpr const char* tail = "u8 count (= rows of the reference table), count × f64 in table order";
  static constexpr const char* rule = "count other than the table's rows: malformed";
};
template <>
struct Layout<StartRun> {
  static constexpr auto fields =
      std::tuple{field("decimation", &StartRun::decimation, "ticks"),
                 field("samples_per_frame", &StartRun::samples_per_frame),
                 field("duration_ticks", &StartRun::duration_ticks, "ticks"), field("mode", &StartRun::mode)};
  static constexpr const char* tail = "";
  static constexpr const char* rule =
      "decimation ≥ 1; samples_per_frame 0: as many as fit; duration_ticks 0: until STOP";
};
template <>
struct Layout<Stop> {
  static constexpr auto fields = std::tuple{};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "";
};
template <>
struct Layout<PilSensors> {
  static constexpr auto fields = std::tuple{field("step", &PilSensors::step),
                                            field("i_ds_A", &PilSensors::i_ds_A, "A"),
                                            field("i_qs_A", &PilSensors::i_qs_A, "A"),
                                            field("theta_rad", &PilSensors::theta_rad, "rad"),
                                            field("omega_rad_per_s", &PilSensors::omega_rad_per_s, "rad/s"),
                                            field("v_dc_V", &PilSensors::v_dc_V, "V")};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "any float value";
};
template <>
struct Layout<GetStats> {
  static constexpr auto fields = std::tuple{};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "";
};
template <>
struct Layout<ClearFault> {
  static constexpr auto fields = std::tuple{};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "";
};
template <>
struct Layout<Status> {
  static constexpr auto fields =
      std::tuple{field("state", &Status::state),           field("fault", &Status::fault),
                 field("answers", &Status::answers),       field("result", &Status::result),
                 field("controller", &Status::controller), field("tick", &Status::tick, "ticks")};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "answers: the type answered, 0 unsolicited";
};
template <>
struct Layout<TargetStats> {
  static constexpr auto fields =
      std::tuple{field("clock_Hz", &TargetStats::clock_Hz, "Hz"),
                 field("control_Hz", &TargetStats::control_Hz, "Hz"),
                 field("control_ticks", &TargetStats::control_ticks, "ticks"),
                 field("overruns", &TargetStats::overruns),
                 field("cycles_last", &TargetStats::cycles_last, "cycles"),
                 field("cycles_max", &TargetStats::cycles_max, "cycles"),
                 field("cycles_mean", &TargetStats::cycles_mean, "cycles"),
                 field("jitter_max_cycles", &TargetStats::jitter_max_cycles, "cycles"),
                 field("stack_used_bytes", &TargetStats::stack_used_bytes, "bytes"),
                 field("stack_size_bytes", &TargetStats::stack_size_bytes, "bytes"),
                 field("telemetry_dropped", &TargetStats::telemetry_dropped)};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "0: not measured";
};
template <>
struct Layout<RunEnd> {
  static constexpr auto fields = std::tuple{field("run", &RunEnd::run),
                                            field("first_tick", &RunEnd::first_tick, "ticks"),
                                            field("last_tick", &RunEnd::last_tick, "ticks"),
                                            field("decimation", &RunEnd::decimation, "ticks"),
                                            field("samples", &RunEnd::samples),
                                            field("frames", &RunEnd::frames),
                                            field("state", &RunEnd::state),
                                            field("fault", &RunEnd::fault)};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "decimation ≥ 1; state idle or faulted; the counts agree (below)";
};
template <>
struct Layout<TelemetryHeader> {
  static constexpr auto fields = std::tuple{field("count", &TelemetryHeader::channel_count)};
  static constexpr const char* tail = "per channel: str name (1..15), str unit (0..7), f32 scale";
  static constexpr const char* rule = "count 1..32; scale finite, ≠ 0";
};
template <>
struct Layout<Telemetry> {
  static constexpr auto fields =
      std::tuple{field("sequence", &Telemetry::sequence), field("tick", &Telemetry::tick, "ticks"),
                 field("decimation", &Telemetry::decimation, "ticks"),
                 field("channels", &Telemetry::channel_count), field("samples", &Telemetry::sample_count)};
  static constexpr const char* tail = "channels × samples f32, sample-major";
  static constexpr const char* rule = "decimation ≥ 1; channels 1..32; samples ≥ 1; channels × samples ≤ 252";
};
template <>
struct Layout<PilCommand> {
  static constexpr auto fields = std::tuple{field("step", &PilCommand::step),
                                            field("v_ds_V", &PilCommand::v_ds_V, "V"),
                                            field("v_qs_V", &PilCommand::v_qs_V, "V"),
                                            field("i_qse_ref_A", &PilCommand::i_qse_ref_A, "A"),
                                            field("s_rad_per_s", &PilCommand::s_rad_per_s, "rad/s"),
                                            field("i_qse_A", &PilCommand::i_qse_A, "A"),
                                            field("i_dse_A", &PilCommand::i_dse_A, "A"),
                                            field("v_dse_V", &PilCommand::v_dse_V, "V"),
                                            field("v_qse_V", &PilCommand::v_qse_V, "V"),
                                            field("flags", &PilCommand::flags)};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "flags: bits 0..3 only (below)";
};

template <>
struct Layout<CaptureArm> {
  static constexpr auto fields = std::tuple{field("channel", &CaptureArm::channel),
                                            field("level", &CaptureArm::level, "the channel's"),
                                            field("edge", &CaptureArm::edge),
                                            field("mode", &CaptureArm::mode),
                                            field("pre_samples", &CaptureArm::pre_samples, "samples"),
                                            field("post_samples", &CaptureArm::post_samples, "samples"),
                                            field("auto_ticks", &CaptureArm::auto_ticks, "ticks")};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "post_samples ≥ 1; mode auto: auto_ticks ≥ 1; level finite";
};
template <>
struct Layout<CaptureCommand> {
  static constexpr auto fields = std::tuple{field("action", &CaptureCommand::action)};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "";
};
template <>
struct Layout<CaptureStatus> {
  static constexpr auto fields =
      std::tuple{field("answers", &CaptureStatus::answers),
                 field("result", &CaptureStatus::result),
                 field("state", &CaptureStatus::state),
                 field("mode", &CaptureStatus::mode),
                 field("edge", &CaptureStatus::edge),
                 field("channel", &CaptureStatus::channel),
                 field("level", &CaptureStatus::level, "the channel's"),
                 field("capture", &CaptureStatus::capture),
                 field("capacity_samples", &CaptureStatus::capacity_samples, "samples"),
                 field("pre_samples", &CaptureStatus::pre_samples, "samples"),
                 field("post_samples", &CaptureStatus::post_samples, "samples"),
                 field("trigger_tick", &CaptureStatus::trigger_tick, "ticks"),
                 field("cause", &CaptureStatus::cause),
                 field("sent_samples", &CaptureStatus::sent_samples, "samples")};
  static constexpr const char* tail = "";
  static constexpr const char* rule = "answers: the type answered, 0 unsolicited";
};
template <>
struct Layout<CaptureData> {
  static constexpr auto fields = std::tuple{field("capture", &CaptureData::capture),
                                            field("trigger_tick", &CaptureData::trigger_tick, "ticks"),
                                            field("pre_samples", &CaptureData::pre_samples, "samples"),
                                            field("total_samples", &CaptureData::total_samples, "samples"),
                                            field("offset", &CaptureData::offset, "samples"),
                                            field("cause", &CaptureData::cause),
                                            field("channels", &CaptureData::channel_count),
                                            field("samples", &CaptureData::sample_count)};
  static constexpr const char* tail = "channels × samples f32, sample-major";
  static constexpr const char* rule =
      "channels 1..32; samples ≥ 1; channels × samples ≤ 250; pre < total; offset + samples ≤ total";
};

// ---- The field codec ------------------------------------------------------------------------------

namespace codec {

inline void put(Writer& w, std::uint8_t v) noexcept {
  w.u8(v);
}
inline void put(Writer& w, std::uint16_t v) noexcept {
  w.u16(v);
}
inline void put(Writer& w, std::uint32_t v) noexcept {
  w.u32(v);
}
inline void put(Writer& w, std::uint64_t v) noexcept {
  w.u64(v);
}
inline void put(Writer& w, float v) noexcept {
  w.f32(v);
}
inline void put(Writer& w, double v) noexcept {
  w.f64(v);
}
template <std::size_t N>
void put(Writer& w, const FixedString<N>& s) noexcept {
  w.str(s);
}
template <std::size_t N>
void put(Writer& w, const std::array<std::uint8_t, N>& bytes) noexcept {
  for (const std::uint8_t b : bytes) w.u8(b);
}
inline void put(Writer& w, ParamId id) noexcept {
  w.u8(static_cast<std::uint8_t>(id.table));  // any byte: an unknown table is answered, not malformed
  w.u16(id.row);
}
template <typename E>
requires std::is_enum_v<E>
void put(Writer& w, E value) noexcept {
  const auto raw = static_cast<std::uint8_t>(value);
  if (raw >= EnumInfo<E>::count) w.fail();
  w.u8(raw);
}

inline void take(Reader& r, std::uint8_t& v) noexcept {
  v = r.u8();
}
inline void take(Reader& r, std::uint16_t& v) noexcept {
  v = r.u16();
}
inline void take(Reader& r, std::uint32_t& v) noexcept {
  v = r.u32();
}
inline void take(Reader& r, std::uint64_t& v) noexcept {
  v = r.u64();
}
inline void take(Reader& r, float& v) noexcept {
  v = r.f32();
}
inline void take(Reader& r, double& v) noexcept {
  v = r.f64();
}
template <std::size_t N>
void take(Reader& r, FixedString<N>& s) noexcept {
  r.str(s);
}
template <std::size_t N>
void take(Reader& r, std::array<std::uint8_t, N>& bytes) noexcept {
  for (std::uint8_t& b : bytes) b = r.u8();
}
inline void take(Reader& r, ParamId& id) noexcept {
  id.table = static_cast<ParamTable>(r.u8());
  id.row = r.u16();
}
template <typename E>
requires std::is_enum_v<E>
void take(Reader& r, E& value) noexcept {
  const std::uint8_t raw = r.u8();
  if (raw >= EnumInfo<E>::count) {
    r.fail();
    value = E{};
    return;
  }
  value = static_cast<E>(raw);
}

/// Writes / reads M's fixed fields in Layout order.
template <typename M>
void write_fields(Writer& w, const M& m) noexcept {
  std::apply([&](const auto&... f) { (put(w, m.*(f.member)), ...); }, Layout<M>::fields);
}
template <typename M>
void read_fields(Reader& r, M& m) noexcept {
  std::apply([&](const auto&... f) { (take(r, m.*(f.member)), ...); }, Layout<M>::fields);
}

}  // namespace codec

}  // namespace smc::protocol
