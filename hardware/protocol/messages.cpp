#include "hardware/protocol/messages.h"

#include "hardware/protocol/idl.h"

#include <bit>
#include <cmath>

namespace smc::protocol {

namespace {

bool valid_channel(const TelemetryChannel& c) noexcept {
  return c.name.size > 0 && std::isfinite(c.scale) && c.scale != 0.0f;
}

}  // namespace

const char* message_name(std::uint8_t type) noexcept {
  switch (type) {
#define SMC_X(id_, enum_, S_, name_, sender_, answer_) \
  case id_:                                            \
    return name_;
    SMC_PROTOCOL_MESSAGES(SMC_X)
#undef SMC_X
    default:
      return "?";
  }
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

bool operator==(const CaptureData& a, const CaptureData& b) noexcept {
  if (a.capture != b.capture || a.trigger_tick != b.trigger_tick || a.pre_samples != b.pre_samples ||
      a.total_samples != b.total_samples || a.offset != b.offset || a.cause != b.cause ||
      a.channel_count != b.channel_count || a.sample_count != b.sample_count)
    return false;
  const std::size_t n = std::size_t{a.channel_count} * a.sample_count;
  if (n > kMaxCaptureDataValues) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (std::bit_cast<std::uint32_t>(a.values[i]) != std::bit_cast<std::uint32_t>(b.values[i])) return false;
  return true;
}

const char* describe(CaptureState state) noexcept {
  switch (state) {
    case CaptureState::idle:
      return "idle";
    case CaptureState::armed:
      return "armed";
    case CaptureState::triggered:
      return "triggered";
    case CaptureState::transferring:
      return "transferring";
  }
  return "?";
}

// ---- The codecs: each message's Layout<M>::fields (idl.h) in order; what a Layout's `rule` refuses
// beyond the field types is valid() below; the variable tails are the write_message / read_message
// overloads further down.
namespace {

template <typename M>
bool valid(const M&) noexcept {
  return true;
}
bool valid(const StartRun& m) noexcept {
  return m.decimation >= 1;
}
bool valid(const PilCommand& m) noexcept {
  return (m.flags & ~kPilFlagsMask) == 0;
}
bool valid(const CaptureArm& m) noexcept {
  return m.post_samples >= 1 && std::isfinite(m.level) &&
         (m.mode != CaptureMode::automatic || m.auto_ticks >= 1);
}
bool valid(const AuthChallenge& m) noexcept {
  return (m.flags & ~kAuthFlagsMask) == 0;
}
// RUN_END: state idle or faulted, fault none exactly when idle, and the counts agree.
bool valid(const RunEnd& m) noexcept {
  if (m.decimation == 0 || m.state == TargetState::running) return false;
  if ((m.state == TargetState::idle) != (m.fault == FaultCode::none)) return false;
  if (m.samples == 0) return m.last_tick == m.first_tick && m.frames == 0;
  // Unsigned arithmetic wraps alike on both ends: the check is exact, also for absurd values.
  return m.frames >= 1 && m.frames <= m.samples &&
         m.last_tick - m.first_tick == (m.samples - 1) * m.decimation;
}

template <typename M>
void write_message(Writer& w, const M& m) noexcept {
  static_assert(Layout<M>::tail[0] == '\0', "a message with a variable tail needs its own write_message");
  if (!valid(m)) w.fail();
  codec::write_fields(w, m);
}
template <typename M>
void read_message(Reader& r, M& m) noexcept {
  codec::read_fields(r, m);
  if (r.ok() && !valid(m)) r.fail();
}

// SET_REFERENCE: u8 count (= rows of the reference table), count x f64 in table order.
void write_message(Writer& w, const SetReference& m) noexcept {
  const auto table = control::reference_param_table();
  w.u8(static_cast<std::uint8_t>(table.size()));
  for (const auto& row : table) w.f64(static_cast<double>(m.params.*row.field));
}
void read_message(Reader& r, SetReference& m) noexcept {
  const auto table = control::reference_param_table();
  if (r.u8() != table.size()) {
    r.fail();
    return;
  }
  for (const auto& row : table) m.params.*row.field = static_cast<control::real_t>(r.f64());
}

// TELEMETRY_HEADER: u8 count (1..32), per channel: str name (1..15), str unit (0..7), f32 scale.
void write_message(Writer& w, const TelemetryHeader& m) noexcept {
  if (m.channel_count == 0 || m.channel_count > kMaxChannels) {
    w.fail();
    return;
  }
  codec::write_fields(w, m);
  for (std::size_t i = 0; i < m.channel_count; ++i) {
    const TelemetryChannel& c = m.channels[i];
    if (!valid_channel(c)) w.fail();
    w.str(c.name);
    w.str(c.unit);
    w.f32(c.scale);
  }
}
void read_message(Reader& r, TelemetryHeader& m) noexcept {
  codec::read_fields(r, m);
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

// TELEMETRY: the fixed fields, then channels x samples f32, sample-major.
void write_message(Writer& w, const Telemetry& m) noexcept {
  const std::size_t n = std::size_t{m.channel_count} * m.sample_count;
  if (m.decimation == 0 || m.channel_count == 0 || m.channel_count > kMaxChannels || m.sample_count == 0 ||
      n > kMaxTelemetryValues) {
    w.fail();
    return;
  }
  codec::write_fields(w, m);
  for (std::size_t i = 0; i < n; ++i) w.f32(m.values[i]);
}
void read_message(Reader& r, Telemetry& m) noexcept {
  codec::read_fields(r, m);
  const std::size_t n = std::size_t{m.channel_count} * m.sample_count;
  if (!r.ok() || m.decimation == 0 || m.channel_count == 0 || m.channel_count > kMaxChannels ||
      m.sample_count == 0 || n > kMaxTelemetryValues || r.remaining() != 4 * n) {
    m.channel_count = m.sample_count = 0;
    r.fail();
    return;
  }
  for (std::size_t i = 0; i < n; ++i) m.values[i] = r.f32();
}

// CAPTURE_DATA: the fixed fields, then channels x samples f32, sample-major.
bool valid_shape(const CaptureData& m) noexcept {
  const std::size_t n = std::size_t{m.channel_count} * m.sample_count;
  return m.channel_count >= 1 && m.channel_count <= kMaxChannels && m.sample_count >= 1 &&
         n <= kMaxCaptureDataValues && m.pre_samples < m.total_samples &&
         std::size_t{m.offset} + m.sample_count <= m.total_samples;
}
void write_message(Writer& w, const CaptureData& m) noexcept {
  if (!valid_shape(m)) {
    w.fail();
    return;
  }
  codec::write_fields(w, m);
  const std::size_t n = std::size_t{m.channel_count} * m.sample_count;
  for (std::size_t i = 0; i < n; ++i) w.f32(m.values[i]);
}
void read_message(Reader& r, CaptureData& m) noexcept {
  codec::read_fields(r, m);
  if (!r.ok() || !valid_shape(m) || r.remaining() != 4 * std::size_t{m.channel_count} * m.sample_count) {
    m.channel_count = m.sample_count = 0;
    r.fail();
    return;
  }
  const std::size_t n = std::size_t{m.channel_count} * m.sample_count;
  for (std::size_t i = 0; i < n; ++i) m.values[i] = r.f32();
}

}  // namespace

#define SMC_X(id_, enum_, S_, name_, sender_, answer_)  \
  void write_payload(Writer& w, const S_& m) noexcept { \
    write_message(w, m);                                \
  }                                                     \
  void read_payload(Reader& r, S_& m) noexcept {        \
    read_message(r, m);                                 \
  }
SMC_PROTOCOL_MESSAGES(SMC_X)
#undef SMC_X

}  // namespace smc::protocol
