#include "hardware/target/session.h"

#include <algorithm>
#include <cstring>

#include "control/reference.h"
#include "hardware/protocol/idl.h"
#include "hardware/protocol/schema.h"

namespace smc::target {

using protocol::CommandResult;
using protocol::DecodeStatus;
using protocol::FaultCode;
using protocol::MsgType;
using protocol::ParamStatus;
using protocol::ParamTable;
using protocol::TargetState;

namespace {

constexpr std::uint8_t type_byte(MsgType t) noexcept {
  return static_cast<std::uint8_t>(t);
}

// The firmware id, cut to what fits the field (assign() refuses a longer text whole).
protocol::FixedString<protocol::kFirmwareIdMax> firmware_string(const char* id) noexcept {
  protocol::FixedString<protocol::kFirmwareIdMax> s;
  if (id == nullptr) return s;
  const std::size_t n = std::min(std::strlen(id), protocol::kFirmwareIdMax);
  s.assign(std::string_view(id, n));
  return s;
}

}  // namespace

TargetSession::TargetSession(const TargetConfig& config, TargetBackend& backend, ByteSink& sink,
                             const protocol::ParamSet& initial, control::ControllerKind initial_kind) noexcept
    : config_(config),
      backend_(backend),
      sink_(sink),
      decoder_(config.frame_timeout_us),
      params_(initial),
      kind_(initial_kind),
      capture_(config.capture_storage) {
  hello_.role = protocol::Role::target;
  hello_.schema_hash = protocol::schema_hash();
  hello_.tick_Hz = config_.tick_Hz;
  hello_.max_payload = static_cast<std::uint16_t>(protocol::kMaxPayload);
  hello_.firmware_id = firmware_string(config_.firmware_id);
}

template <typename M>
bool TargetSession::send(const M& m, bool droppable) noexcept {
  const std::size_t n = protocol::encode_message(m, out_);
  if (n == 0) return false;  // cannot happen for the messages built here; nothing half-sent
  const bool taken = sink_.write(std::span<const std::uint8_t>(out_.data(), n), droppable);
  if (taken)
    ++counters_.frames_sent;
  else if (!droppable)
    ++counters_.replies_refused;
  return taken;
}

void TargetSession::send_status(std::uint8_t answers, CommandResult result) noexcept {
  protocol::Status s;
  s.state = state_;
  s.fault = fault_;
  s.answers = answers;
  s.result = result;
  s.controller = kind_;
  s.tick = tick_;
  send(s);
}

void TargetSession::on_bytes(std::span<const std::uint8_t> bytes, std::uint64_t now_us) noexcept {
  decoder_.feed(bytes, now_us, [&](const protocol::Frame& frame) { handle(frame); });
}

void TargetSession::handle(const protocol::Frame& frame) noexcept {
  ++counters_.frames_received;
  // The T->H types are as unknown to a target as any other byte. Every type it receives must have a
  // command() overload: a message added to the list without one does not compile.
  bool known = false;
  protocol::visit_message(frame.type, [&](auto tag) {
    using M = typename decltype(tag)::type;
    if constexpr (protocol::kTargetReceives<M>) {
      known = true;
      // Decode first, whatever the state: a frame that does not decode is malformed in every state.
      M m;
      if (protocol::decode_message(frame, m) != DecodeStatus::ok) {
        ++counters_.malformed;
        send_status(frame.type, CommandResult::malformed);
        return;
      }
      command(m);
    }
  });
  if (!known) {
    ++counters_.unknown;
    send_status(frame.type, CommandResult::unknown_message);
  }
}

bool TargetSession::gate(MsgType type, bool allowed_when_faulted) noexcept {
  if (!handshaken_) {
    send_status(type_byte(type), CommandResult::not_ready);
    return false;
  }
  if (config_.auth_required && !authenticated_) {
    ++counters_.unauthenticated;
    send_status(type_byte(type), CommandResult::unauthenticated);
    return false;
  }
  if (state_ == TargetState::faulted && !allowed_when_faulted) {
    send_status(type_byte(type), CommandResult::faulted);
    return false;
  }
  return true;
}

void TargetSession::command(const protocol::Hello& m) noexcept {
  on_hello(m);
}

void TargetSession::command(const protocol::Heartbeat& m) noexcept {
  // Every heartbeat feeds the drive's watchdog (also before a handshake: liveness is about the
  // link). Between runs there is nothing to feed: a run starts with a fed watchdog.
  if (state_ == TargetState::running) backend_.feed_watchdog();
  send(m);
  // The end of the last run again, after the echo (which keeps its round-trip time): a host that
  // lost the first copy learns within a heartbeat period that the run is over.
  if (run_end_repeats_left_ > 0 && state_ != TargetState::running && send(run_end_)) {
    --run_end_repeats_left_;
    ++counters_.run_end_repeats;
  }
}

void TargetSession::command(const protocol::ParamRead& m) noexcept {
  if (gate(MsgType::param_read, true)) on_param_read(m);
}

void TargetSession::command(const protocol::ParamWrite& m) noexcept {
  if (gate(MsgType::param_write, false)) on_param_write(m);
}

void TargetSession::command(const protocol::SelectController& m) noexcept {
  if (gate(MsgType::select_controller, false))
    send_status(type_byte(MsgType::select_controller), on_select(m));
}

void TargetSession::command(const protocol::SetReference& m) noexcept {
  if (gate(MsgType::set_reference, false))
    send_status(type_byte(MsgType::set_reference), on_set_reference(m));
}

void TargetSession::command(const protocol::StartRun& m) noexcept {
  if (!gate(MsgType::start_run, false)) return;
  const CommandResult r = on_start(m);
  if (r == CommandResult::busy && state_ == TargetState::running) {
    // A retried START_RUN whose first answer was lost: the host anchors t = 0 on this tick.
    protocol::Status st;
    st.state = state_;
    st.answers = type_byte(MsgType::start_run);
    st.result = r;
    st.controller = kind_;
    st.tick = first_tick_;
    send(st);
    return;
  }
  send_status(type_byte(MsgType::start_run), r);
}

void TargetSession::command(const protocol::Stop&) noexcept {
  // STOP always wins: in every state, before a handshake and without authentication.
  on_stop();
  send_status(type_byte(MsgType::stop), CommandResult::ok);
}

void TargetSession::command(const protocol::ClearFault&) noexcept {
  if (!gate(MsgType::clear_fault, true)) return;
  if (state_ == TargetState::faulted) {  // the only way out of a latched fault
    state_ = TargetState::idle;
    fault_ = FaultCode::none;
  }
  send_status(type_byte(MsgType::clear_fault), CommandResult::ok);
}

void TargetSession::command(const protocol::AuthResponse& m) noexcept {
  if (!handshaken_) {
    send_status(type_byte(MsgType::auth_response), CommandResult::not_ready);
    return;
  }
  on_auth_response(m);
}

void TargetSession::command(const protocol::PilSensors& m) noexcept {
  if (!gate(MsgType::pil_sensors, false)) return;
  if (state_ != TargetState::running || mode_ != protocol::RunMode::pil) {
    send_status(type_byte(MsgType::pil_sensors), CommandResult::busy);  // not in a PIL run
    return;
  }
  on_pil_sensors(m);
}

void TargetSession::command(const protocol::GetStats&) noexcept {
  if (!gate(MsgType::get_stats, true)) return;
  protocol::TargetStats st;
  backend_.stats(st);
  st.telemetry_dropped = static_cast<std::uint32_t>(counters_.telemetry_dropped);
  send(st);
}

void TargetSession::command(const protocol::CaptureArm& m) noexcept {
  if (!gate(MsgType::capture_arm, true)) return;
  send_capture_status(type_byte(MsgType::capture_arm), capture_.arm(m, backend_.channels()));
}

void TargetSession::command(const protocol::CaptureCommand& m) noexcept {
  if (!gate(MsgType::capture_command, true)) return;
  send_capture_status(type_byte(MsgType::capture_command), capture_.command(m.action));
}

void TargetSession::send_capture_status(std::uint8_t answers, CommandResult result) noexcept {
  protocol::CaptureStatus s;
  capture_.status(s);
  s.answers = answers;
  s.result = result;
  s.capacity_samples = static_cast<std::uint16_t>(capture_.capacity(backend_.channels().channel_count));
  if (s.state == protocol::CaptureState::transferring && answers == 0) ++counters_.captures;
  send(s);
}

void TargetSession::transfer_capture() noexcept {
  if (capture_.state() != protocol::CaptureState::transferring || sink_.backlog() > kCaptureBacklogBytes)
    return;
  if (!capture_.next_frame(capture_frame_)) return;
  // Droppable: a sink with no room refuses it whole, and the same frame is offered on a later tick.
  if (!send(capture_frame_, true)) return;
  ++counters_.capture_frames;
  if (capture_.frame_sent()) send_capture_status(0, CommandResult::ok);  // done: idle or armed again
}

void TargetSession::on_hello(const protocol::Hello& theirs) noexcept {
  // Always answered, so a mismatched host learns why; only a matching HELLO unlocks commands.
  handshaken_ = protocol::check_hello(hello_, theirs) == protocol::HandshakeResult::ok;
  // Every HELLO starts a new authentication: the session's proof is void.
  authenticated_ = false;
  send(hello_);
  send(backend_.channels());
  if (!handshaken_) {
    challenge_live_ = false;
    return;
  }
  host_hello_ = theirs;
  protocol::AuthChallenge c;
  c.flags = static_cast<std::uint8_t>((has_key() ? protocol::kAuthKey : 0) |
                                      (config_.auth_required ? protocol::kAuthRequired : 0));
  if (has_key()) {
    // A fresh nonce from the OS, used for one answer only. A HELLO repeated before the challenge was
    // answered (the host's retry on a slow link) gets the same one again, so the host's answer to
    // either challenge is good; once answered, or after a link loss, the next HELLO gets a new one.
    if (!challenge_live_) config_.auth->random(challenge_);
    challenge_live_ = true;
    c.nonce = challenge_;
  }
  send(c);
}

void TargetSession::on_auth_response(const protocol::AuthResponse& m) noexcept {
  protocol::AuthResult r;
  if (!has_key()) {
    r.verdict = protocol::AuthVerdict::no_key;
  } else if (!challenge_live_) {
    r.verdict = protocol::AuthVerdict::no_challenge;
  } else {
    challenge_live_ = false;  // one answer per challenge, right or wrong
    protocol::Mac expected{};
    const bool built = protocol::auth_mac(*config_.auth, protocol::AuthProver::host, challenge_, m.host_nonce,
                                          host_hello_, hello_, expected);
    if (built && config_.auth->equal(expected, m.mac)) {
      authenticated_ = true;
      r.verdict = protocol::AuthVerdict::ok;
      protocol::auth_mac(*config_.auth, protocol::AuthProver::target, challenge_, m.host_nonce, host_hello_,
                         hello_, r.mac);
    } else {
      r.verdict = protocol::AuthVerdict::refused;
    }
  }
  if (r.verdict == protocol::AuthVerdict::ok)
    ++counters_.auth_ok;
  else
    ++counters_.auth_refused;
  send(r);
}

void TargetSession::on_param_read(const protocol::ParamRead& m) noexcept {
  protocol::ParamValue v;
  v.id = m.id;
  v.status = protocol::read_param(params_, m.id, v.value);
  send(v);
}

void TargetSession::on_param_write(const protocol::ParamWrite& m) noexcept {
  protocol::ParamValue v;
  v.id = m.id;
  v.value = 0.0;  // an unknown id holds nothing
  const ParamStatus known = protocol::read_param(params_, m.id, v.value);
  if (known != ParamStatus::ok) {
    v.status = known;
    send(v);
    return;
  }
  // Drive and reference parameters shape the run in progress (rates, flux, the reference's
  // timing): only between runs. Gains may change at any tick boundary.
  if (state_ == TargetState::running && m.id.table != ParamTable::controller_gains) {
    v.status = ParamStatus::busy;
    send(v);
    return;
  }
  protocol::ParamSet candidate = params_;
  v.status = protocol::write_param(candidate, m.id, m.value);
  if (v.status == ParamStatus::ok) v.status = backend_.check_write(m.id, m.value);
  if (v.status == ParamStatus::ok) {
    params_ = candidate;
    if (state_ == TargetState::running) gains_staged_ = true;
  }
  protocol::read_param(params_, m.id, v.value);  // the value held now (rounded to real_t)
  send(v);
}

CommandResult TargetSession::on_select(const protocol::SelectController& m) noexcept {
  if (state_ == TargetState::running) return CommandResult::busy;
  if (static_cast<std::size_t>(m.kind) >= control::kControllerCount) return CommandResult::invalid_value;
  kind_ = m.kind;
  return CommandResult::ok;
}

CommandResult TargetSession::on_set_reference(const protocol::SetReference& m) noexcept {
  if (state_ == TargetState::running) return CommandResult::busy;
  const auto table = control::reference_param_table();
  for (const auto& row : table)  // all rows or none
    if (control::check_param(row.spec, static_cast<double>(m.params.*(row.field))) != control::ParamCheck::ok)
      return CommandResult::invalid_value;
  params_.reference = m.params;
  return CommandResult::ok;
}

CommandResult TargetSession::on_start(const protocol::StartRun& m) noexcept {
  if (state_ == TargetState::running) return CommandResult::busy;
  if (m.decimation < 1) return CommandResult::invalid_value;  // the decoder refuses it already
  const std::size_t channels = backend_.channels().channel_count;
  const std::size_t max_samples = protocol::max_samples_per_frame(channels);
  if (max_samples == 0) return CommandResult::invalid_value;  // a backend without a valid channel list
  // The watchdog in the drive's ticks (the session's tick rate), rounded up.
  RunSetup sup;
  const std::uint64_t wd = (config_.watchdog_us * config_.tick_Hz + 999999u) / 1000000u;
  sup.watchdog_ticks = static_cast<std::uint32_t>(std::min<std::uint64_t>(wd, 0xFFFFFFFFu));
  sup.ramp_ticks = config_.ramp_ticks;
  sup.mode = m.mode;
  const CommandResult r = backend_.begin_run(params_, kind_, sup);
  if (r != CommandResult::ok) return r;
  // An identification test (table ident) is one run's: the run took it, the next run is a normal one
  // unless the host sets a test again (a host whose sequence broke off leaves no test behind).
  params_.ident.test = control::real_t(0);
  params_.ident.commission = control::real_t(0);
  state_ = TargetState::running;
  fault_ = FaultCode::none;
  mode_ = m.mode;
  decimation_ = m.decimation;
  samples_per_frame_ = static_cast<std::uint32_t>(
      m.samples_per_frame == 0 ? max_samples : std::min<std::size_t>(m.samples_per_frame, max_samples));
  duration_ticks_ = m.duration_ticks;
  run_ticks_ = 0;
  gains_staged_ = false;  // begin_run took the current gains
  sequence_ = 0;
  first_tick_ = last_sample_tick_ = tick_;  // the next tick is the run's first, always sampled
  run_samples_ = 0;
  run_end_repeats_left_ = 0;  // the previous run's end is old news
  batch_.channel_count = static_cast<std::uint8_t>(channels);
  batch_.decimation = m.decimation;
  batch_.sample_count = 0;
  ++counters_.runs;
  capture_.on_run_start();
  return CommandResult::ok;
}

void TargetSession::on_stop() noexcept {
  // A fault stays latched (CLEAR_FAULT clears it): stopping is not acknowledging.
  if (state_ == TargetState::running) end_run(FaultCode::none);
}

void TargetSession::flush_batch() noexcept {
  if (batch_.sample_count == 0) return;
  batch_.sequence = sequence_++;  // consumed even when the sink drops the frame: the host sees a gap
  counters_.samples += batch_.sample_count;
  if (send(batch_, true))
    ++counters_.telemetry_sent;
  else
    ++counters_.telemetry_dropped;
  batch_.sample_count = 0;
}

void TargetSession::end_run(FaultCode fault) noexcept {
  flush_batch();
  backend_.end_run();
  gains_staged_ = false;
  if (fault == FaultCode::heartbeat_timeout) ++counters_.watchdog_trips;
  state_ = fault == FaultCode::none ? TargetState::idle : TargetState::faulted;
  fault_ = fault;
  send_status(0, CommandResult::ok);  // unsolicited: the run is over
  run_end_.run = static_cast<std::uint32_t>(counters_.runs);
  run_end_.first_tick = first_tick_;
  run_end_.last_tick = run_samples_ == 0 ? first_tick_ : last_sample_tick_;
  run_end_.decimation = static_cast<std::uint16_t>(decimation_);
  run_end_.samples = run_samples_;
  run_end_.frames = sequence_;
  run_end_.state = state_;
  run_end_.fault = fault_;
  send(run_end_);
  run_end_repeats_left_ = protocol::kRunEndRepeats;
  if (capture_.on_run_end()) send_capture_status(0, CommandResult::ok);  // complete, shorter
}

void TargetSession::on_tick(std::uint64_t /*now_us*/) noexcept {
  const std::uint64_t this_tick = tick_++;
  transfer_capture();  // idle or not: a capture outlives its run
  if (state_ != TargetState::running) return;
  if (mode_ == protocol::RunMode::pil) {  // the host's PIL_SENSORS tick the drive, not the clock
    if (gains_staged_ && backend_.post_gains(params_.gains)) gains_staged_ = false;
    poll_pil();
    return;
  }

  // The drive takes posted gains at its next tick boundary, all at once; a post the drive has not
  // taken yet is retried on the next tick with the newest values.
  if (gains_staged_ && backend_.post_gains(params_.gains)) gains_staged_ = false;

  const std::size_t channels = batch_.channel_count;
  FaultCode fault = FaultCode::none;
  const bool more = backend_.tick(std::span<float>(values_.data(), channels), fault);
  if (capture_.on_sample(std::span<const float>(values_.data(), channels), this_tick))
    send_capture_status(0, CommandResult::ok);  // triggered, or complete
  if (run_ticks_ % decimation_ == 0) {
    if (batch_.sample_count == 0) batch_.tick = this_tick;
    last_sample_tick_ = this_tick;
    ++run_samples_;
    std::copy_n(values_.begin(), channels, batch_.values.begin() + batch_.sample_count * channels);
    if (++batch_.sample_count == samples_per_frame_) flush_batch();
  }
  ++run_ticks_;

  if (!more) {
    end_run(fault);
  } else if (duration_ticks_ > 0 && run_ticks_ >= duration_ticks_) {
    end_run(FaultCode::none);
  }
}

void TargetSession::on_pil_sensors(const protocol::PilSensors& m) noexcept {
  backend_.feed_watchdog();  // a lock-step host is alive as long as it steps
  if (gains_staged_ && backend_.post_gains(params_.gains)) gains_staged_ = false;
  if (!backend_.pil_submit(m)) {
    send_status(static_cast<std::uint8_t>(MsgType::pil_sensors), CommandResult::busy);
    return;
  }
  poll_pil();  // a backend that computes at once answers now
}

void TargetSession::poll_pil() noexcept {
  protocol::PilCommand c;
  FaultCode fault = FaultCode::none;
  while (state_ == TargetState::running && backend_.pil_poll(c, fault)) {
    if (send(c)) ++counters_.pil_steps;
    if (fault != FaultCode::none) end_run(fault);
  }
}

void TargetSession::on_link_lost() noexcept {
  if (state_ == TargetState::running) {
    backend_.end_run();
    state_ = TargetState::idle;
    fault_ = FaultCode::none;
    gains_staged_ = false;
    batch_.sample_count = 0;
  }
  handshaken_ = false;
  authenticated_ = false;
  challenge_live_ = false;
  run_end_repeats_left_ = 0;
  capture_.reset();
  decoder_.reset();
}

}  // namespace smc::target
