#include "hardware/protocol/messages.h"

#include <bit>
#include <cmath>

namespace smc::protocol {

namespace {

// An enum whose valid values are 0 .. count-1: written as its byte, read back only if in range.
template <typename E>
void write_enum(Writer& w, E value, std::size_t count) noexcept {
  const auto raw = static_cast<std::uint8_t>(value);
  if (raw >= count) w.fail();
  w.u8(raw);
}

template <typename E>
E read_enum(Reader& r, std::size_t count) noexcept {
  const std::uint8_t raw = r.u8();
  if (raw >= count) {
    r.fail();
    return E{};
  }
  return static_cast<E>(raw);
}

void write_id(Writer& w, ParamId id) noexcept {
  w.u8(static_cast<std::uint8_t>(id.table));  // any byte: an unknown table is answered, not malformed
  w.u16(id.row);
}

ParamId read_id(Reader& r) noexcept {
  ParamId id;
  id.table = static_cast<ParamTable>(r.u8());
  id.row = r.u16();
  return id;
}

bool valid_channel(const TelemetryChannel& c) noexcept {
  return c.name.size > 0 && std::isfinite(c.scale) && c.scale != 0.0f;
}

}  // namespace

const char* message_name(std::uint8_t type) noexcept {
  switch (static_cast<MsgType>(type)) {
    case MsgType::hello:
      return "HELLO";
    case MsgType::heartbeat:
      return "HEARTBEAT";
    case MsgType::auth_challenge:
      return "AUTH_CHALLENGE";
    case MsgType::auth_response:
      return "AUTH_RESPONSE";
    case MsgType::auth_result:
      return "AUTH_RESULT";
    case MsgType::param_read:
      return "PARAM_READ";
    case MsgType::param_write:
      return "PARAM_WRITE";
    case MsgType::param_value:
      return "PARAM_VALUE";
    case MsgType::select_controller:
      return "SELECT_CONTROLLER";
    case MsgType::set_reference:
      return "SET_REFERENCE";
    case MsgType::start_run:
      return "START_RUN";
    case MsgType::stop:
      return "STOP";
    case MsgType::pil_sensors:
      return "PIL_SENSORS";
    case MsgType::get_stats:
      return "GET_STATS";
    case MsgType::clear_fault:
      return "CLEAR_FAULT";
    case MsgType::status:
      return "STATUS";
    case MsgType::stats:
      return "STATS";
    case MsgType::run_end:
      return "RUN_END";
    case MsgType::pil_command:
      return "PIL_COMMAND";
    case MsgType::telemetry_header:
      return "TELEMETRY_HEADER";
    case MsgType::telemetry:
      return "TELEMETRY";
  }
  return "?";
}

HandshakeResult check_hello(const Hello& mine, const Hello& theirs) noexcept {
  if (mine.protocol_version != theirs.protocol_version) return HandshakeResult::version_mismatch;
  if (mine.schema_hash != theirs.schema_hash) return HandshakeResult::schema_mismatch;
  if (mine.role == theirs.role) return HandshakeResult::same_role;
  if (mine.max_payload < kMaxPayload || theirs.max_payload < kMaxPayload)
    return HandshakeResult::payload_too_small;
  return HandshakeResult::ok;
}

const char* describe(HandshakeResult result) noexcept {
  switch (result) {
    case HandshakeResult::ok:
      return "ok";
    case HandshakeResult::version_mismatch:
      return "protocol versions differ";
    case HandshakeResult::schema_mismatch:
      return "parameter schemas differ (schema hash)";
    case HandshakeResult::same_role:
      return "the peer has the same role (a loopback?)";
    case HandshakeResult::payload_too_small:
      return "the peer accepts less than the maximum payload";
  }
  return "?";
}

const char* describe(TargetState state) noexcept {
  switch (state) {
    case TargetState::idle:
      return "idle";
    case TargetState::running:
      return "running";
    case TargetState::faulted:
      return "faulted";
  }
  return "?";
}

const char* describe(FaultCode fault) noexcept {
  switch (fault) {
    case FaultCode::none:
      return "no fault";
    case FaultCode::heartbeat_timeout:
      return "heartbeat timeout";
    case FaultCode::overcurrent:
      return "overcurrent";
    case FaultCode::overspeed:
      return "overspeed";
    case FaultCode::non_finite_state:
      return "non-finite state";
    case FaultCode::invalid_parameters:
      return "invalid parameters";
    case FaultCode::internal:
      return "internal error";
    case FaultCode::travel_limit:
      return "travel limit";
    case FaultCode::run_length:
      return "run length limit";
  }
  return "?";
}

const char* describe(CommandResult result) noexcept {
  switch (result) {
    case CommandResult::ok:
      return "ok";
    case CommandResult::invalid_value:
      return "invalid value";
    case CommandResult::busy:
      return "not allowed in this state";
    case CommandResult::faulted:
      return "target faulted";
    case CommandResult::not_ready:
      return "no handshake yet";
    case CommandResult::unknown_message:
      return "unknown message";
    case CommandResult::malformed:
      return "malformed message";
    case CommandResult::unauthenticated:
      return "not authenticated";
  }
  return "?";
}

bool operator==(const SetReference& a, const SetReference& b) noexcept {
  for (const auto& row : control::reference_param_table()) {
    if (std::bit_cast<std::uint64_t>(static_cast<double>(a.params.*row.field)) !=
        std::bit_cast<std::uint64_t>(static_cast<double>(b.params.*row.field)))
      return false;
  }
  return true;
}

bool operator==(const TelemetryHeader& a, const TelemetryHeader& b) noexcept {
  if (a.channel_count != b.channel_count || a.channel_count > kMaxChannels) return false;
  for (std::size_t i = 0; i < a.channel_count; ++i)
    if (!(a.channels[i] == b.channels[i])) return false;
  return true;
}

bool operator==(const Telemetry& a, const Telemetry& b) noexcept {
  if (a.sequence != b.sequence || a.tick != b.tick || a.decimation != b.decimation ||
      a.channel_count != b.channel_count || a.sample_count != b.sample_count)
    return false;
  const std::size_t n = std::size_t{a.channel_count} * a.sample_count;
  if (n > kMaxTelemetryValues) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (std::bit_cast<std::uint32_t>(a.values[i]) != std::bit_cast<std::uint32_t>(b.values[i])) return false;
  return true;
}

// ---- HELLO: u16 version, u8 role, u32 schema hash, u32 tick_Hz, u16 max payload, str firmware id
void write_payload(Writer& w, const Hello& m) noexcept {
  w.u16(m.protocol_version);
  write_enum(w, m.role, 2);
  w.u32(m.schema_hash);
  w.u32(m.tick_Hz);
  w.u16(m.max_payload);
  w.str(m.firmware_id);
}
void read_payload(Reader& r, Hello& m) noexcept {
  m.protocol_version = r.u16();
  m.role = read_enum<Role>(r, 2);
  m.schema_hash = r.u32();
  m.tick_Hz = r.u32();
  m.max_payload = r.u16();
  r.str(m.firmware_id);
}

// ---- HEARTBEAT: u32 counter
void write_payload(Writer& w, const Heartbeat& m) noexcept {
  w.u32(m.counter);
}
void read_payload(Reader& r, Heartbeat& m) noexcept {
  m.counter = r.u32();
}

// ---- PARAM_READ: u8 table, u16 row
void write_payload(Writer& w, const ParamRead& m) noexcept {
  write_id(w, m.id);
}
void read_payload(Reader& r, ParamRead& m) noexcept {
  m.id = read_id(r);
}

// ---- PARAM_WRITE: u8 table, u16 row, f64 value
void write_payload(Writer& w, const ParamWrite& m) noexcept {
  write_id(w, m.id);
  w.f64(m.value);
}
void read_payload(Reader& r, ParamWrite& m) noexcept {
  m.id = read_id(r);
  m.value = r.f64();
}

// ---- PARAM_VALUE: u8 table, u16 row, u8 status, f64 value
void write_payload(Writer& w, const ParamValue& m) noexcept {
  write_id(w, m.id);
  write_enum(w, m.status, kParamStatusCount);
  w.f64(m.value);
}
void read_payload(Reader& r, ParamValue& m) noexcept {
  m.id = read_id(r);
  m.status = read_enum<ParamStatus>(r, kParamStatusCount);
  m.value = r.f64();
}

// ---- SELECT_CONTROLLER: u8 kind
void write_payload(Writer& w, const SelectController& m) noexcept {
  write_enum(w, m.kind, control::kControllerCount);
}
void read_payload(Reader& r, SelectController& m) noexcept {
  m.kind = read_enum<control::ControllerKind>(r, control::kControllerCount);
}

// ---- SET_REFERENCE: u8 count (= rows of the reference table), count x f64 in table order
void write_payload(Writer& w, const SetReference& m) noexcept {
  const auto table = control::reference_param_table();
  w.u8(static_cast<std::uint8_t>(table.size()));
  for (const auto& row : table) w.f64(static_cast<double>(m.params.*row.field));
}
void read_payload(Reader& r, SetReference& m) noexcept {
  const auto table = control::reference_param_table();
  if (r.u8() != table.size()) {
    r.fail();
    return;
  }
  for (const auto& row : table) m.params.*row.field = static_cast<control::real_t>(r.f64());
}

// ---- START_RUN: u16 decimation (>= 1), u8 samples per frame, u32 duration in ticks, u8 mode
void write_payload(Writer& w, const StartRun& m) noexcept {
  if (m.decimation == 0) w.fail();
  w.u16(m.decimation);
  w.u8(m.samples_per_frame);
  w.u32(m.duration_ticks);
  write_enum(w, m.mode, kRunModeCount);
}
void read_payload(Reader& r, StartRun& m) noexcept {
  m.decimation = r.u16();
  if (m.decimation == 0) r.fail();
  m.samples_per_frame = r.u8();
  m.duration_ticks = r.u32();
  m.mode = read_enum<RunMode>(r, kRunModeCount);
}

// ---- PIL_SENSORS: u32 step, f32 i_ds, i_qs, theta, omega, v_dc (any value: a failed sensor's NaN
// is the drive's to handle)
void write_payload(Writer& w, const PilSensors& m) noexcept {
  w.u32(m.step);
  w.f32(m.i_ds_A);
  w.f32(m.i_qs_A);
  w.f32(m.theta_rad);
  w.f32(m.omega_rad_per_s);
  w.f32(m.v_dc_V);
}
void read_payload(Reader& r, PilSensors& m) noexcept {
  m.step = r.u32();
  m.i_ds_A = r.f32();
  m.i_qs_A = r.f32();
  m.theta_rad = r.f32();
  m.omega_rad_per_s = r.f32();
  m.v_dc_V = r.f32();
}

// ---- PIL_COMMAND: u32 step, f32 v_ds, v_qs, i*_qse, s, i_qse, i_dse, v_dse, v_qse, u8 flags
// (PilFlags only)
void write_payload(Writer& w, const PilCommand& m) noexcept {
  if ((m.flags & ~kPilFlagsMask) != 0) w.fail();
  w.u32(m.step);
  w.f32(m.v_ds_V);
  w.f32(m.v_qs_V);
  w.f32(m.i_qse_ref_A);
  w.f32(m.s_rad_per_s);
  w.f32(m.i_qse_A);
  w.f32(m.i_dse_A);
  w.f32(m.v_dse_V);
  w.f32(m.v_qse_V);
  w.u8(m.flags);
}
void read_payload(Reader& r, PilCommand& m) noexcept {
  m.step = r.u32();
  m.v_ds_V = r.f32();
  m.v_qs_V = r.f32();
  m.i_qse_ref_A = r.f32();
  m.s_rad_per_s = r.f32();
  m.i_qse_A = r.f32();
  m.i_dse_A = r.f32();
  m.v_dse_V = r.f32();
  m.v_qse_V = r.f32();
  m.flags = r.u8();
  if ((m.flags & ~kPilFlagsMask) != 0) r.fail();
}

// ---- GET_STATS: empty
void write_payload(Writer&, const GetStats&) noexcept {}
void read_payload(Reader&, GetStats&) noexcept {}

// ---- STATS: u32 clock_Hz, u32 control_Hz, u64 control_ticks, then u32 overruns, cycles_last,
// cycles_max, cycles_mean, jitter_max_cycles, stack_used_bytes, stack_size_bytes, telemetry_dropped
void write_payload(Writer& w, const TargetStats& m) noexcept {
  w.u32(m.clock_Hz);
  w.u32(m.control_Hz);
  w.u64(m.control_ticks);
  w.u32(m.overruns);
  w.u32(m.cycles_last);
  w.u32(m.cycles_max);
  w.u32(m.cycles_mean);
  w.u32(m.jitter_max_cycles);
  w.u32(m.stack_used_bytes);
  w.u32(m.stack_size_bytes);
  w.u32(m.telemetry_dropped);
}
void read_payload(Reader& r, TargetStats& m) noexcept {
  m.clock_Hz = r.u32();
  m.control_Hz = r.u32();
  m.control_ticks = r.u64();
  m.overruns = r.u32();
  m.cycles_last = r.u32();
  m.cycles_max = r.u32();
  m.cycles_mean = r.u32();
  m.jitter_max_cycles = r.u32();
  m.stack_used_bytes = r.u32();
  m.stack_size_bytes = r.u32();
  m.telemetry_dropped = r.u32();
}

// ---- RUN_END: u32 run, u64 first_tick, u64 last_tick, u16 decimation, u64 samples, u32 frames,
// u8 state (idle or faulted), u8 fault (none exactly when idle); the counts must agree
namespace {
bool valid_run_end(const RunEnd& m) noexcept {
  if (m.decimation == 0 || m.state == TargetState::running) return false;
  if ((m.state == TargetState::idle) != (m.fault == FaultCode::none)) return false;
  if (m.samples == 0) return m.last_tick == m.first_tick && m.frames == 0;
  // Unsigned arithmetic wraps alike on both ends: the check is exact, also for absurd values.
  return m.frames >= 1 && m.frames <= m.samples &&
         m.last_tick - m.first_tick == (m.samples - 1) * m.decimation;
}
}  // namespace

void write_payload(Writer& w, const RunEnd& m) noexcept {
  if (!valid_run_end(m)) w.fail();
  w.u32(m.run);
  w.u64(m.first_tick);
  w.u64(m.last_tick);
  w.u16(m.decimation);
  w.u64(m.samples);
  w.u32(m.frames);
  write_enum(w, m.state, 3);
  write_enum(w, m.fault, kFaultCodeCount);
}
void read_payload(Reader& r, RunEnd& m) noexcept {
  m.run = r.u32();
  m.first_tick = r.u64();
  m.last_tick = r.u64();
  m.decimation = r.u16();
  m.samples = r.u64();
  m.frames = r.u32();
  m.state = read_enum<TargetState>(r, 3);
  m.fault = read_enum<FaultCode>(r, kFaultCodeCount);
  if (r.ok() && !valid_run_end(m)) r.fail();
}

// ---- STOP: empty
void write_payload(Writer&, const Stop&) noexcept {}
void read_payload(Reader&, Stop&) noexcept {}
void write_payload(Writer&, const ClearFault&) noexcept {}
void read_payload(Reader&, ClearFault&) noexcept {}

// ---- STATUS: u8 state, u8 fault, u8 answers, u8 result, u8 controller, u64 tick
void write_payload(Writer& w, const Status& m) noexcept {
  write_enum(w, m.state, 3);
  write_enum(w, m.fault, kFaultCodeCount);
  w.u8(m.answers);
  write_enum(w, m.result, kCommandResultCount);
  write_enum(w, m.controller, control::kControllerCount);
  w.u64(m.tick);
}
void read_payload(Reader& r, Status& m) noexcept {
  m.state = read_enum<TargetState>(r, 3);
  m.fault = read_enum<FaultCode>(r, kFaultCodeCount);
  m.answers = r.u8();
  m.result = read_enum<CommandResult>(r, kCommandResultCount);
  m.controller = read_enum<control::ControllerKind>(r, control::kControllerCount);
  m.tick = r.u64();
}

// ---- TELEMETRY_HEADER: u8 count (1..32), per channel: str name (1..15), str unit (0..7), f32 scale
void write_payload(Writer& w, const TelemetryHeader& m) noexcept {
  if (m.channel_count == 0 || m.channel_count > kMaxChannels) {
    w.fail();
    return;
  }
  w.u8(m.channel_count);
  for (std::size_t i = 0; i < m.channel_count; ++i) {
    const TelemetryChannel& c = m.channels[i];
    if (!valid_channel(c)) w.fail();
    w.str(c.name);
    w.str(c.unit);
    w.f32(c.scale);
  }
}
void read_payload(Reader& r, TelemetryHeader& m) noexcept {
  m.channel_count = r.u8();
  if (m.channel_count == 0 || m.channel_count > kMaxChannels) {
    m.channel_count = 0;
    r.fail();
    return;
  }
  for (std::size_t i = 0; i < m.channel_count && r.ok(); ++i) {
    TelemetryChannel& c = m.channels[i];
    r.str(c.name);
    r.str(c.unit);
    c.scale = r.f32();
    if (!valid_channel(c)) r.fail();
  }
}

// ---- TELEMETRY: u32 sequence, u64 tick, u16 decimation, u8 channels, u8 samples, f32 values
void write_payload(Writer& w, const Telemetry& m) noexcept {
  const std::size_t n = std::size_t{m.channel_count} * m.sample_count;
  if (m.decimation == 0 || m.channel_count == 0 || m.channel_count > kMaxChannels || m.sample_count == 0 ||
      n > kMaxTelemetryValues) {
    w.fail();
    return;
  }
  w.u32(m.sequence);
  w.u64(m.tick);
  w.u16(m.decimation);
  w.u8(m.channel_count);
  w.u8(m.sample_count);
  for (std::size_t i = 0; i < n; ++i) w.f32(m.values[i]);
}
void read_payload(Reader& r, Telemetry& m) noexcept {
  m.sequence = r.u32();
  m.tick = r.u64();
  m.decimation = r.u16();
  m.channel_count = r.u8();
  m.sample_count = r.u8();
  const std::size_t n = std::size_t{m.channel_count} * m.sample_count;
  if (!r.ok() || m.decimation == 0 || m.channel_count == 0 || m.channel_count > kMaxChannels ||
      m.sample_count == 0 || n > kMaxTelemetryValues || r.remaining() != 4 * n) {
    m.channel_count = m.sample_count = 0;
    r.fail();
    return;
  }
  for (std::size_t i = 0; i < n; ++i) m.values[i] = r.f32();
}

}  // namespace smc::protocol
