#pragma once
// A target's side of the link protocol (docs/protocol.md, "Target behaviour"): the session logic
// every target runs, whatever drives its motor. Target code: no Qt, no heap, no exceptions, no RTTI,
// no clock reads (the caller passes the time in).
//
// Inputs:  received bytes (on_bytes, any chunking) and one on_tick() per control tick, at tick_Hz,
//          idle or not (the tick counter is the target's clock); both with a monotonic time in µs
//          (the decoder's frame timeout; the watchdog counts the drive's ticks).
// Outputs: complete frames handed to a ByteSink (answers, unsolicited STATUS, TELEMETRY), and calls
//          into a TargetBackend (the drive, control::Drive: with a plant simulation on smc-target,
//          with the on-target plant or the host's plant (PIL) in the firmware).
// Behaviour: a run ends with its last TELEMETRY, an unsolicited STATUS and RUN_END (its accounting),
//          RUN_END repeated after the next kRunEndRepeats HEARTBEAT echoes; handshake (HELLO) gating,
//          parameter reads and validated writes (gains posted to the drive during a run; the drive applies
//          them at its next tick boundary), controller and reference selection, runs with decimated, batched
//          telemetry, STOP, faults. The heartbeat watchdog and its torque ramp are the drive's
//          (control::DriveSupervisor): the session feeds it on every HEARTBEAT and ends the run when the
//          drive reports heartbeat_timeout. Triggered capture (capture.h): every tick of an own-plant
//          run goes to the capture; a complete capture is sent as CAPTURE_DATA, at most one frame a
//          tick and only while the sink's backlog is at most kCaptureBacklogBytes (TELEMETRY first).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "control/controller_params.h"
#include "control/scalar.h"
#include "hardware/protocol/auth.h"
#include "hardware/protocol/frame.h"
#include "hardware/protocol/messages.h"
#include "hardware/protocol/params.h"
#include "hardware/target/capture.h"

namespace smc::target {

/// Where the session's outgoing frames go. Each write() is exactly one complete frame.
class ByteSink {
 public:
  /// `droppable` is true for TELEMETRY only: a sink whose queue is full may drop such a frame (whole,
  /// never in part) and return false. Every other frame (a reply, a STATUS, a PIL_COMMAND) should be
  /// taken; a sink whose memory is bounded may refuse one when full (whole, return false), and the
  /// session counts it (replies_refused) - a host that does not read its replies loses some.
  virtual bool write(std::span<const std::uint8_t> frame, bool droppable) = 0;
  /// Bytes queued and not yet on the wire (a sink that cannot tell: 0). The session sends capture
  /// data only while this is small, so a capture never delays telemetry or replies by much.
  virtual std::size_t backlog() const { return 0; }

 protected:
  ~ByteSink() = default;  // never deleted through this interface (no heap on a target)
};

/// How a run starts: its mode, and the watchdog in the drive's position ticks (the session's ticks).
struct RunSetup {
  protocol::RunMode mode = protocol::RunMode::own_plant;
  std::uint32_t watchdog_ticks = 0;  ///< ticks without a HEARTBEAT before the ramp; 0: none
  std::uint32_t ramp_ticks = 50;     ///< ticks of the torque ramp 1 -> 0
};

/// The drive the session controls. The session calls begin_run, then tick/post_gains/feed_watchdog
/// between ticks, then end_run exactly once per successful begin_run.
class TargetBackend {
 public:
  /// The telemetry channel list (sent after HELLO); the same for the backend's lifetime.
  virtual const protocol::TelemetryHeader& channels() const = 0;
  /// Extra target rules for a write that passed the table's range check (ok, read_only, busy, ...).
  virtual protocol::ParamStatus check_write(protocol::ParamId id, double value) const = 0;
  /// Validates the parameters and starts a run with a fed watchdog: ok, or invalid_value (not started).
  virtual protocol::CommandResult begin_run(const protocol::ParamSet& params, control::ControllerKind kind,
                                            const RunSetup& supervision) = 0;
  /// One control tick: writes this tick's channel values (channels().channel_count of them). Returns
  /// false when this tick was the run's last: fault none = completed, else the fault (a tripped
  /// watchdog: heartbeat_timeout). The values of that last tick are still a sample of the run.
  virtual bool tick(std::span<float> channel_values, protocol::FaultCode& fault) = 0;
  /// New gains for the drive's next tick boundary (already validated). false: the previous set has not
  /// been taken yet; the session posts again on its next tick.
  virtual bool post_gains(const control::ControllerGains& gains) = 0;
  /// A HEARTBEAT (or, in a PIL run, a PIL_SENSORS) arrived during the run.
  virtual void feed_watchdog() = 0;
  /// PIL run: one drive tick on the host's readings. false: not accepted (the previous step is still
  /// being computed). The result comes from pil_poll, at once or from a later control interrupt.
  virtual bool pil_submit(const protocol::PilSensors& sensors) = 0;
  /// PIL run: the result of a submitted step, once. `fault` other than none: the run is over.
  virtual bool pil_poll(protocol::PilCommand& command, protocol::FaultCode& fault) = 0;
  /// The execution profile (the session adds its own telemetry_dropped).
  virtual void stats(protocol::TargetStats& stats) const = 0;
  /// Stops the run (idempotent for the backend; the session calls it once per run).
  virtual void end_run() = 0;

 protected:
  ~TargetBackend() = default;
};

struct TargetConfig {
  const char* firmware_id = "smc-target";  ///< up to kFirmwareIdMax bytes (longer: cut)
  std::uint32_t tick_Hz = 5000;            ///< rate of on_tick() (position-controller ticks)
  std::uint64_t watchdog_us = 200000;      ///< a run expects a HEARTBEAT at least this often (0: none)
  std::uint32_t ramp_ticks = 50;           ///< watchdog torque ramp 1 -> 0 (about 10 ms of ticks)
  /// Control commands (PARAM_READ/WRITE, SELECT_CONTROLLER, SET_REFERENCE, START_RUN, PIL_SENSORS,
  /// GET_STATS, CLEAR_FAULT) only in an authenticated session: smc-target sets it when it has a key
  /// or listens beyond loopback. Without a key the session can then never run (docs/protocol.md).
  bool auth_required = false;
  /// The key and crypto (auth.h); nullptr or !has_key(): this target cannot authenticate a host.
  protocol::AuthCrypto* auth = nullptr;
  /// A received frame not complete this long after its header is discarded (FrameDecoder::expire):
  /// the host's frames are at most 99 bytes (9 ms at 115,200 baud), and a truncated one must not
  /// hold the heartbeats behind it past the watchdog (50 + one heartbeat period < 200 ms).
  std::uint64_t frame_timeout_us = 50000;
  /// The triggered capture's ring (capture.h), owned by the caller: capacity() = size / channels
  /// samples. Empty: this target has no capture (CAPTURE_ARM answered invalid_value).
  std::span<float> capture_storage{};
};

/// A CAPTURE_DATA frame goes out only while the sink holds at most this many bytes (one largest
/// frame): the capture takes the link's spare time, telemetry and replies never wait behind it.
inline constexpr std::size_t kCaptureBacklogBytes = protocol::kMaxFrameSize;

/// Counters of the session (the decoder's are in decoder_counters()).
struct SessionCounters {
  std::uint64_t frames_received = 0;    ///< valid frames decoded from the link
  std::uint64_t frames_sent = 0;        ///< frames taken by the sink (all types)
  std::uint64_t telemetry_sent = 0;     ///< TELEMETRY frames taken by the sink
  std::uint64_t telemetry_dropped = 0;  ///< TELEMETRY frames the sink dropped (sequence consumed)
  std::uint64_t replies_refused = 0;    ///< other frames the sink refused (its bounded queue full)
  std::uint64_t samples = 0;            ///< samples put into TELEMETRY frames (sent or dropped)
  std::uint64_t malformed = 0;          ///< frames answered STATUS malformed
  std::uint64_t unknown = 0;            ///< frames answered STATUS unknown_message
  std::uint64_t runs = 0;               ///< runs started
  std::uint64_t watchdog_trips = 0;     ///< runs ended by the drive's watchdog (heartbeat_timeout)
  std::uint64_t pil_steps = 0;          ///< PIL_COMMAND frames sent
  std::uint64_t auth_ok = 0;            ///< AUTH_RESPONSEs verified
  std::uint64_t auth_refused = 0;       ///< AUTH_RESPONSEs refused (wrong MAC, no challenge, no key)
  std::uint64_t unauthenticated = 0;    ///< commands refused with STATUS unauthenticated
  std::uint64_t run_end_repeats = 0;    ///< RUN_END copies sent after HEARTBEAT echoes
  std::uint64_t captures = 0;           ///< captures completed (their transfer began)
  std::uint64_t capture_frames = 0;     ///< CAPTURE_DATA frames taken by the sink
};

class TargetSession {
 public:
  TargetSession(const TargetConfig& config, TargetBackend& backend, ByteSink& sink,
                const protocol::ParamSet& initial, control::ControllerKind initial_kind) noexcept;
  TargetSession(const TargetSession&) = delete;
  TargetSession& operator=(const TargetSession&) = delete;

  /// Decodes `bytes` and handles every complete frame (answers go to the sink at once).
  void on_bytes(std::span<const std::uint8_t> bytes, std::uint64_t now_us) noexcept;
  /// One control tick (always at tick_Hz). During a run: staged gains posted, backend tick,
  /// sampling, batching, and the end of the run; in a PIL run, the drive's answers are sent.
  void on_tick(std::uint64_t now_us) noexcept;
  /// The link is gone (TCP client disconnected): a run ends without frames (backend.end_run, state
  /// idle; a fault stays until acknowledged), the handshake is forgotten, partial input dropped.
  void on_link_lost() noexcept;

  protocol::TargetState state() const noexcept { return state_; }
  protocol::FaultCode fault() const noexcept { return fault_; }
  std::uint64_t tick() const noexcept { return tick_; }  ///< control ticks since construction
  const protocol::ParamSet& params() const noexcept { return params_; }
  control::ControllerKind controller() const noexcept { return kind_; }
  bool handshaken() const noexcept { return handshaken_; }
  bool authenticated() const noexcept { return authenticated_; }
  /// HELLO matched and, if this target has a key, the host authenticated: the link's handshake
  /// timeout stops here.
  bool handshake_complete() const noexcept { return handshaken_ && (!has_key() || authenticated_); }
  std::uint32_t decimation() const noexcept { return decimation_; }
  protocol::RunMode mode() const noexcept { return mode_; }
  std::uint32_t samples_per_frame() const noexcept { return samples_per_frame_; }
  std::uint64_t run_ticks() const noexcept { return run_ticks_; }  ///< ticks of the current/last run
  /// The last run's RUN_END (run 0: no run has ended yet).
  const protocol::RunEnd& last_run_end() const noexcept { return run_end_; }
  const protocol::DecoderCounters& decoder_counters() const noexcept { return decoder_.counters(); }
  const SessionCounters& counters() const noexcept { return counters_; }
  const TargetConfig& config() const noexcept { return config_; }
  const Capture& capture() const noexcept { return capture_; }

 private:
  void handle(const protocol::Frame& frame) noexcept;
  /// Whether a command of `type` may run now (handshake, authentication, fault); answers it if not.
  bool gate(protocol::MsgType type, bool allowed_when_faulted) noexcept;
  // One overload per message a target receives (message_list.h), called after it decoded.
  void command(const protocol::Hello& m) noexcept;
  void command(const protocol::Heartbeat& m) noexcept;
  void command(const protocol::ParamRead& m) noexcept;
  void command(const protocol::ParamWrite& m) noexcept;
  void command(const protocol::SelectController& m) noexcept;
  void command(const protocol::SetReference& m) noexcept;
  void command(const protocol::StartRun& m) noexcept;
  void command(const protocol::Stop& m) noexcept;
  void command(const protocol::ClearFault& m) noexcept;
  void command(const protocol::AuthResponse& m) noexcept;
  void command(const protocol::PilSensors& m) noexcept;
  void command(const protocol::GetStats& m) noexcept;
  void command(const protocol::CaptureArm& m) noexcept;
  void command(const protocol::CaptureCommand& m) noexcept;
  void send_capture_status(std::uint8_t answers, protocol::CommandResult result) noexcept;
  /// Sends the next CAPTURE_DATA if one is due and the sink has room for it (once per tick).
  void transfer_capture() noexcept;
  void on_hello(const protocol::Hello& theirs) noexcept;
  void on_auth_response(const protocol::AuthResponse& m) noexcept;
  bool has_key() const noexcept { return config_.auth != nullptr && config_.auth->has_key(); }
  void on_param_read(const protocol::ParamRead& m) noexcept;
  void on_param_write(const protocol::ParamWrite& m) noexcept;
  protocol::CommandResult on_select(const protocol::SelectController& m) noexcept;
  protocol::CommandResult on_set_reference(const protocol::SetReference& m) noexcept;
  protocol::CommandResult on_start(const protocol::StartRun& m) noexcept;
  void on_stop() noexcept;
  void on_pil_sensors(const protocol::PilSensors& m) noexcept;
  void poll_pil() noexcept;
  void end_run(protocol::FaultCode fault) noexcept;
  void flush_batch() noexcept;
  void send_status(std::uint8_t answers, protocol::CommandResult result) noexcept;
  template <typename M>
  bool send(const M& m, bool droppable = false) noexcept;

  TargetConfig config_;
  TargetBackend& backend_;
  ByteSink& sink_;
  protocol::FrameDecoder decoder_;
  protocol::Hello hello_{};  ///< this target's HELLO
  protocol::ParamSet params_;
  control::ControllerKind kind_;
  protocol::TargetState state_ = protocol::TargetState::idle;
  protocol::FaultCode fault_ = protocol::FaultCode::none;
  bool handshaken_ = false;
  // Authentication (auth.h): the host's HELLO of this handshake, and the challenge it may answer once.
  protocol::Hello host_hello_{};
  protocol::Nonce challenge_{};
  bool challenge_live_ = false;
  bool authenticated_ = false;
  std::uint64_t tick_ = 0;

  // The run.
  bool gains_staged_ = false;  ///< a gain write waits to be posted to the drive
  protocol::RunMode mode_ = protocol::RunMode::own_plant;
  std::uint32_t decimation_ = 1;
  std::uint32_t samples_per_frame_ = 1;
  std::uint32_t duration_ticks_ = 0;
  std::uint64_t run_ticks_ = 0;
  std::uint32_t sequence_ = 0;
  std::uint64_t first_tick_ = 0;  ///< tick of the run's first sample
  std::uint64_t last_sample_tick_ = 0;
  std::uint64_t run_samples_ = 0;  ///< samples of this run (in frames sent or dropped)
  protocol::RunEnd run_end_{};     ///< the last run's end, repeated after heartbeat echoes
  std::uint8_t run_end_repeats_left_ = 0;
  std::array<float, protocol::kMaxChannels> values_{};
  protocol::Telemetry batch_{};
  SessionCounters counters_;
  Capture capture_;
  protocol::CaptureData capture_frame_{};
  std::array<std::uint8_t, protocol::kMaxFrameSize> out_{};
};

}  // namespace smc::target
