#pragma once
// The host's side of the link: one connection to one target, as a state machine driven by the
// transport's signals and QTimers (no nested event loops, nothing blocks). Create it in the thread
// it is to run in (LinkThread does this off the UI thread) and call its slots from there, or
// queued (QMetaObject::invokeMethod) from elsewhere; its signals are then delivered queued.
//
//   disconnected --connect_to--> connecting --opened--> handshaking --HELLO, header, auth ok--> ready
//   ready --start_run: SELECT_CONTROLLER, SET_REFERENCE, START_RUN--> running --RUN_END idle--> ready
//   running/ready --RUN_END (or STATUS) faulted--> faulted --acknowledge (CLEAR_FAULT)--> ready
//   any --port error, silence > silence_timeout_ms, handshake refused/timed out--> disconnected
//        (then, with auto_reconnect, connecting again after a backoff of 100 ms doubling to 2 s)
// A run ends on its RUN_END (the target's count of its samples and frames; repeated after heartbeat
// echoes, so a lost copy costs a heartbeat period); an end STATUS without RUN_END ends it after
// run_end_timeout_ms, unconfirmed. t = 0 of the recording is the run's first tick (the START_RUN answer,
// or derived from a TELEMETRY's sequence when that answer was lost), never the first frame received.
//
// Authentication (protocol/auth.h, target_link_auth.cpp): the target's AUTH_CHALLENGE after its HELLO
// says whether it has a key. With LinkOptions::key_file the host answers it and verifies the target's
// proof (mutual); a target with a key and a host without one, or the reverse, do not run together.
//
// Liveness: a HEARTBEAT every heartbeat_ms in ready/running/faulted; the echo gives the round-trip
// time; no byte for silence_timeout_ms means the target is gone. Requests (parameter reads/writes,
// commands) go one at a time; an unanswered request is sent again after request_timeout_ms, up to
// request_retries times (all requests are idempotent; a START_RUN whose answer was lost shows up
// as telemetry or as "busy, running"), then the operation fails.
//
// Execution profile: every stats_period_ms in ready/running/faulted a GET_STATS, beside the request
// queue like HEARTBEAT (target_link.cpp says why); each STATS is emitted as stats_received(). A
// target that answers STATUS unknown_message is asked no more until the next connection, and
// stats_unavailable() says so; one that stays silent gets stats_unavailable() after a few polls (and
// is still asked: an answer resumes stats_received()).
//
// Triggered capture (target_capture.h, target_link_capture.cpp): arm_capture / capture_command go
// beside the request queue, like GET_STATS (their answer, CAPTURE_STATUS, has a type of its own),
// retried after request_timeout_ms up to request_retries times; every CAPTURE_STATUS is emitted as
// capture_status(); the CAPTURE_DATA frames of a capture are put together and emitted as
// capture_received() once all came, or when the target's transfer is over (a later CAPTURE_STATUS)
// and run_end_timeout_ms passed without the rest, or at a link loss - then with the missing ones marked.
//
// Parameter upload (apply_params): optional local validation against the same tables (nothing
// sent if a value is out of range), then every current value is read, every new value written and
// its read-back compared; on a refusal or mismatch the values already written are restored, so
// nothing is half-applied, and upload_finished() names the parameter and the target's code.
#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <QTimer>
#include <QVector>
#include <cstdint>
#include <memory>
#include <optional>

#include "control/controller_params.h"
#include "control/reference.h"
#include "hardware/byte_inspector.h"
#include "hardware/link_endpoint.h"
#include "hardware/protocol/auth.h"
#include "hardware/protocol/frame.h"
#include "hardware/protocol/messages.h"
#include "hardware/protocol/sequence.h"
#include "hardware/target_capture.h"
#include "hardware/telemetry_recorder.h"

namespace smc::hardware {

class Transport;
class KeyAuth;

enum class LinkState { disconnected, connecting, handshaking, ready, running, faulted };
const char* describe(LinkState s);

// Timeouts: the host's patience, not the target's safety. The target's watchdog (200 ms of missing
// heartbeats, in the target) stops the motor; these only decide when the host gives up on the link.
// Defaults measured on a loaded 2-core desktop (docs/protocol.md, "Host timeouts"); check_link_options
// names a field out of range.
struct LinkOptions {
  int heartbeat_ms = 20;
  int silence_timeout_ms = 500;     ///< no byte for this long: the link is lost (also ends a run)
  int handshake_timeout_ms = 3000;  ///< HELLO is repeated every request_timeout_ms meanwhile
  int connect_timeout_ms = 3000;
  int request_timeout_ms = 250;  ///< an unanswered request is sent again after this long
  int request_retries = 6;
  int frame_timeout_ms = 250;    ///< a received frame not complete this long after its header is dropped
  int run_end_timeout_ms = 500;  ///< after a run's end STATUS, the wait for its RUN_END (accounting)
  int stats_period_ms = 500;     ///< GET_STATS poll period in ready/running/faulted; 0: never
  bool auto_reconnect = false;   ///< reconnect after a link loss (never restarts a run)
  std::uint32_t schema_hash_override = 0;  ///< tests: send this hash instead of ours (0: ours)
  /// Pre-shared key file (hardware/key_auth.h: hex, mode 0600), read at connect_to; empty: no key.
  QString key_file;
};

/// Empty when every field is in range, else e.g. "silence_timeout_ms = 5: allowed 50..600000".
QString check_link_options(const LinkOptions& o);

/// What the user sees in the counters panel (one snapshot, emitted a few times a second).
struct LinkCounters {
  std::uint64_t bytes_rx = 0, bytes_tx = 0;
  std::uint64_t frames = 0;         ///< valid frames received
  std::uint64_t crc_errors = 0;     ///< candidates whose CRC-32C failed
  std::uint64_t length_errors = 0;  ///< headers rejected (check byte or length)
  std::uint64_t resyncs = 0;
  std::uint64_t undecodable = 0;       ///< valid frames whose payload did not decode (or unknown type)
  std::uint64_t telemetry_frames = 0;  ///< TELEMETRY frames accepted
  std::uint64_t samples = 0;           ///< samples in them
  std::uint64_t lost_frames = 0;       ///< from sequence gaps (never interpolated)
  std::uint64_t sequence_gaps = 0;     ///< gap events
  std::uint64_t out_of_order = 0;
  std::uint64_t retransmits = 0;     ///< requests sent again after a timeout
  std::uint64_t frame_timeouts = 0;  ///< partial frames dropped by the frame timeout
  double rtt_ms = -1.0;              ///< last heartbeat round trip (-1: none yet)
  double rtt_max_ms = -1.0;
  double rx_gap_max_ms = 0.0;  ///< longest silence seen since the handshake (sets silence_timeout_ms)
};

struct TargetInfo {
  QString firmware_id;
  std::uint32_t tick_Hz = 0;
  std::uint32_t schema_hash = 0;
  std::uint16_t protocol_version = 0;
};

struct ChannelInfo {
  QString name;
  QString unit;
  float scale = 1.0f;
};

/// One TELEMETRY frame, scaled: sample i at tick first_tick + i * decimation.
struct TelemetryBlock {
  std::uint32_t sequence = 0;
  std::uint64_t first_tick = 0;
  std::uint32_t decimation = 1;
  int channel_count = 0;
  int sample_count = 0;
  QVector<double> values;  ///< sample-major, physical units (wire value * scale)
  double value(int sample, int channel) const { return values[sample * channel_count + channel]; }
};

struct ParamAssignment {
  protocol::ParamId id;
  double value = 0.0;
};

struct UploadResult {
  bool ok = false;
  QString message;  ///< ok: "12 parameters written and read back"; else what failed and why
  int written = 0;  ///< values confirmed by read-back
  bool rolled_back = false;
  std::optional<protocol::ParamStatus> refused;  ///< the target's code, if it refused one
};

struct RunRequest {
  control::ControllerKind controller = control::ControllerKind::hosm;
  control::ReferenceParams reference{};
  std::uint16_t decimation = 1;
  std::uint8_t samples_per_frame = 0;
  std::uint32_t duration_ticks = 0;  ///< 0: until the target ends it (end of its scenario) or stop
  QString recording_path;            ///< empty: no recording
};

/// How a run ended and whether every sample arrived. The target's RUN_END gives the counts; without
/// it (end_confirmed false: the link was lost, or RUN_END never came) they are unknown.
struct RunSummary {
  QString end;  ///< "completed", "stopped", "fault: heartbeat timeout", "link lost: ...", "... (end not
                ///< confirmed ...)"
  std::uint64_t samples = 0;      ///< samples received
  std::uint64_t lost_frames = 0;  ///< TELEMETRY frames of the run not received (start, middle and end)
  bool end_confirmed = false;     ///< RUN_END received: the counts below are the target's
  std::uint64_t samples_expected = 0;
  std::uint64_t samples_missing = 0;  ///< samples_expected - samples (0 when not confirmed)
  std::uint64_t frames_expected = 0;
  std::uint64_t first_tick = 0;  ///< the run's first sample (t = 0 of the recording)
  std::uint64_t last_tick = 0;   ///< its last sample (when confirmed)
  std::uint32_t decimation = 1;
  std::uint32_t tick_Hz = 0;
  QString recording_path;
  QString recording_error;
  /// The run ended as the target says (completed or stopped) and nothing is missing.
  bool complete() const {
    return end_confirmed && samples_missing == 0 &&
           (end == QLatin1String("completed") || end == QLatin1String("stopped"));
  }
};

/// Every row of the chosen tables of `set` as assignments (e.g. all controller gains of a scenario;
/// `excite`: the excitation's table, which a run's upload sends so that an earlier one is switched off).
QVector<ParamAssignment> param_assignments(const protocol::ParamSet& set, bool gains, bool drive,
                                           bool reference, bool excite = false);
/// Every row of one table of `set` (e.g. the ident.* rows of an identification test).
QVector<ParamAssignment> table_assignments(const protocol::ParamSet& set, protocol::ParamTable table);

class TargetLink : public QObject {
  Q_OBJECT
 public:
  explicit TargetLink(QObject* parent = nullptr);
  ~TargetLink() override;

  LinkState state() const { return state_; }
  const LinkCounters& counters() const { return counters_; }
  const TargetInfo& target() const { return info_; }
  const QVector<ChannelInfo>& channels() const { return channels_; }
  QString inspector_dump() const { return inspector_.hex_dump(); }
  /// Milliseconds on the link's monotonic clock (the timestamps of the inspector and heartbeats).
  qint64 now_ms() const { return clock_.elapsed(); }
  qint64 last_heartbeat_sent_ms() const { return last_hb_sent_ms_; }
  bool upload_in_progress() const { return upload_ != nullptr; }
  /// False once the target answered GET_STATS with unknown_message (until the next connection).
  bool stats_supported() const { return stats_supported_; }
  int stats_requests_sent() const { return stats_sent_; }  ///< GET_STATS sent on this connection

 public slots:
  void connect_to(const smc::hardware::LinkEndpoint& endpoint, const smc::hardware::LinkOptions& options);
  void disconnect_from();
  void apply_params(const QVector<smc::hardware::ParamAssignment>& values, bool validate_locally = true);
  void read_params(const QVector<smc::protocol::ParamId>& ids);
  void start_run(const smc::hardware::RunRequest& request);
  /// Stops a run; in faulted state acknowledges the fault (CLEAR_FAULT).
  void stop_run();
  /// Tests: stop sending heartbeats (the target's watchdog must then act).
  void set_heartbeats_enabled(bool enabled) { heartbeats_enabled_ = enabled; }
  void request_inspector_dump() { emit inspector_dump_ready(inspector_.hex_dump()); }
  /// Arms the target's capture (CAPTURE_ARM); refused here (capture_failed) when the channel is not
  /// the target's or a count is out of range.
  void arm_capture(const smc::hardware::CaptureRequest& request);
  /// CAPTURE_COMMAND: disarm, force or query.
  void capture_command(smc::protocol::CaptureAction action);

 signals:
  void state_changed(smc::hardware::LinkState state, const QString& reason);
  void handshake_done(const smc::hardware::TargetInfo& info,
                      const QVector<smc::hardware::ChannelInfo>& channels);
  void telemetry_received(const smc::hardware::TelemetryBlock& block);
  void counters_changed(const smc::hardware::LinkCounters& counters);
  void upload_finished(const smc::hardware::UploadResult& result);
  void params_read(const QVector<smc::hardware::ParamAssignment>& values, const QString& error);
  void run_started(std::uint64_t tick);
  void run_finished(const smc::hardware::RunSummary& summary);
  void status_received(const smc::protocol::Status& status);
  /// The target's execution profile, every stats_period_ms (LinkOptions).
  void stats_received(const smc::protocol::TargetStats& stats);
  /// The target does not report it (`why`: unknown message, or no answer to a few GET_STATS).
  void stats_unavailable(const QString& why);
  void command_failed(const QString& message);
  void inspector_dump_ready(const QString& text);
  /// Every CAPTURE_STATUS (answers and unsolicited changes of state).
  void capture_status(const smc::protocol::CaptureStatus& status);
  /// A capture arrived (complete, or with the samples that did not marked: CaptureResult::received).
  void capture_received(const smc::hardware::CaptureResult& capture);
  /// CAPTURE_ARM / CAPTURE_COMMAND refused (by the host's check or the target) or unanswered.
  void capture_failed(const QString& why);

 private:
  struct Upload;
  struct RxBuffers;
  struct Request {
    QByteArray frame;
    std::uint8_t type = 0;   ///< message type sent
    protocol::ParamId id{};  ///< for parameter requests
    int attempts = 0;
  };
  enum class Op { none, upload, read, run_start, stop };

  void set_state(LinkState s, const QString& reason = {});
  void go_down(const QString& reason);
  void on_opened();
  void on_bytes(const QByteArray& bytes);
  void update_decoder_counters();
  void on_frame(const protocol::Frame& frame);
  // One on_message() per message a host receives (message_list.h), called after it decoded.
  void on_message(const protocol::Hello& hello);
  void on_message(const protocol::Heartbeat& hb);
  void on_message(const protocol::TelemetryHeader& th);
  void on_message(const protocol::PilCommand& pc);
  void maybe_finish_handshake();
  void on_message(const protocol::AuthChallenge& c);
  void on_message(const protocol::AuthResult& r);
  /// Reads options_.key_file into key_; false (and the reason) when it cannot be used.
  bool load_key(QString& error);
  void on_message(const protocol::Status& st);
  void on_message(const protocol::ParamValue& pv);
  void on_message(const protocol::Telemetry& t);
  void on_message(const protocol::TargetStats& st);
  void on_stats_refused(const protocol::Status& st);
  void on_message(const protocol::RunEnd& e);
  void on_message(const protocol::CaptureStatus& st);
  void on_message(const protocol::CaptureData& d);
  void on_capture_refused(const protocol::Status& st);
  void send_capture(const QByteArray& frame, std::uint8_t type);
  void check_capture(qint64 now_ms);
  void deliver_capture(const CaptureResult& c);
  void end_capture(const QString& why);  ///< the link is gone: hand back what came, forget the request
  void end_of_run_seen(const QString& end, LinkState next);
  void check_run_end_deadline(qint64 now_ms);
  std::uint32_t frame_samples() const;  ///< samples per TELEMETRY frame of the run requested
  void poll_stats(qint64 now_ms);
  void reset_stats();  ///< a new connection: ask again, whatever the last target said
  void on_tick();
  void send_frame(const QByteArray& frame);
  template <typename M>
  QByteArray frame_of(const M& m) const;
  void send_request(Request r);
  void request_done();
  void fail_op(const QString& why);
  void upload_next();
  void finish_upload();  ///< emits upload_->result and ends the upload
  void read_next();
  void run_start_next(const protocol::Status* answer);
  void begin_running(std::uint64_t first_tick);
  void finish_run(const QString& end, const protocol::RunEnd* accounting = nullptr);
  void schedule_reconnect();

  std::unique_ptr<Transport> transport_;
  LinkEndpoint endpoint_;
  LinkOptions options_;
  LinkState state_ = LinkState::disconnected;
  protocol::FrameDecoder decoder_;
  protocol::SequenceTracker sequence_;
  ByteInspector inspector_;
  LinkCounters counters_;
  TargetInfo info_;
  QVector<ChannelInfo> channels_;
  QVector<float> scales_;
  bool got_hello_ = false, got_header_ = false;
  // Authentication: the HELLOs of this handshake, and the nonce pairs of responses not yet answered.
  std::unique_ptr<KeyAuth> key_;
  protocol::Hello sent_hello_{}, target_hello_{};
  bool auth_done_ = false;
  QVector<QPair<protocol::Nonce, protocol::Nonce>> auth_pending_;  ///< (nonce_T, nonce_H)

  QElapsedTimer clock_;
  QTimer tick_timer_;       ///< 10 ms: heartbeats, silence, request timeouts, counters, recorder flush
  QTimer reconnect_timer_;  ///< single shot, backoff
  std::unique_ptr<RxBuffers> rx_header_;
  int backoff_ms_ = 100;
  bool want_connected_ = false;
  qint64 last_rx_ms_ = 0;
  qint64 state_since_ms_ = 0;
  qint64 last_hb_sent_ms_ = -1;
  qint64 last_counters_ms_ = 0;
  std::uint32_t hb_counter_ = 0;
  bool heartbeats_enabled_ = true;
  QVector<QPair<std::uint32_t, qint64>> hb_in_flight_;  ///< counter, send time [ns]
  qint64 last_stats_sent_ms_ = -1;
  bool stats_in_flight_ = false;  ///< a GET_STATS sent and not yet answered
  bool stats_supported_ = true;
  int stats_unanswered_ = 0;  ///< consecutive polls without an answer
  int stats_sent_ = 0;

  std::optional<Request> outstanding_;
  qint64 outstanding_since_ms_ = 0;
  Op op_ = Op::none;
  std::unique_ptr<Upload> upload_;
  QVector<protocol::ParamId> read_ids_;
  QVector<ParamAssignment> read_values_;
  RunRequest run_req_;
  int run_step_ = 0;
  TelemetryRecorder recorder_;
  RunSummary run_;
  bool run_active_ = false;
  std::uint64_t run_frames_ = 0;     ///< TELEMETRY frames of the run received
  bool stop_sent_ = false;           ///< the run was stopped by us (its end is "stopped")
  qint64 run_end_deadline_ms_ = -1;  ///< the end STATUS came: RUN_END is due by then
  QString run_end_pending_;          ///< the end that STATUS announced
  LinkState run_end_next_ = LinkState::ready;
  std::uint32_t last_run_end_ = 0;    ///< run number of the last RUN_END taken (repeats ignored)
  std::uint64_t run_tick_floor_ = 0;  ///< SET_REFERENCE's answer tick: the run starts at or after it

  // Triggered capture.
  struct CapturePending {
    QByteArray frame;
    std::uint8_t type = 0;
    int attempts = 0;
    qint64 since_ms = 0;
  };
  std::optional<CapturePending> capture_pending_;
  CaptureAssembler capture_asm_;
  qint64 capture_deadline_ms_ = -1;  ///< the transfer is over: what has not come by then is missing
  QString capture_trigger_;          ///< "theta_ref rising 0.5 (single)" of the last CAPTURE_STATUS
  int capture_capacity_ = 0;         ///< the target's, from its last CAPTURE_STATUS (0: not known)
};

}  // namespace smc::hardware

Q_DECLARE_METATYPE(smc::hardware::LinkEndpoint)
Q_DECLARE_METATYPE(smc::hardware::LinkOptions)
Q_DECLARE_METATYPE(smc::hardware::LinkState)
Q_DECLARE_METATYPE(smc::hardware::LinkCounters)
Q_DECLARE_METATYPE(smc::hardware::TargetInfo)
Q_DECLARE_METATYPE(smc::hardware::TelemetryBlock)
Q_DECLARE_METATYPE(smc::hardware::UploadResult)
Q_DECLARE_METATYPE(smc::hardware::RunRequest)
Q_DECLARE_METATYPE(smc::hardware::RunSummary)
Q_DECLARE_METATYPE(smc::protocol::Status)
Q_DECLARE_METATYPE(smc::protocol::TargetStats)
Q_DECLARE_METATYPE(smc::protocol::CaptureStatus)
Q_DECLARE_METATYPE(smc::protocol::CaptureAction)
Q_DECLARE_METATYPE(smc::hardware::CaptureRequest)
Q_DECLARE_METATYPE(smc::hardware::CaptureResult)
