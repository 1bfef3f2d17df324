#include "hardware/target_link.h"

#include <array>
#include <cmath>
#include <type_traits>

#include "hardware/key_auth.h"
#include "hardware/protocol/idl.h"
#include "hardware/protocol/params.h"
#include "hardware/protocol/schema.h"
#include "hardware/target_link_internal.h"
#include "hardware/transport.h"

namespace smc::hardware {

using namespace smc::protocol;

const char* describe(LinkState s) {
  switch (s) {
    case LinkState::disconnected:
      return "disconnected";
    case LinkState::connecting:
      return "connecting";
    case LinkState::handshaking:
      return "handshaking";
    case LinkState::ready:
      return "ready";
    case LinkState::running:
      return "running";
    case LinkState::faulted:
      return "faulted";
  }
  return "?";
}

namespace {

// Consecutive unanswered GET_STATS after which a silent target's profile counts as unavailable.
constexpr int kStatsUnansweredLimit = 3;

void register_types() {
  static const bool once = [] {
    qRegisterMetaType<LinkEndpoint>();
    qRegisterMetaType<LinkOptions>();
    qRegisterMetaType<LinkState>();
    qRegisterMetaType<LinkCounters>();
    qRegisterMetaType<TargetInfo>();
    qRegisterMetaType<TelemetryBlock>();
    qRegisterMetaType<UploadResult>();
    qRegisterMetaType<RunRequest>();
    qRegisterMetaType<RunSummary>();
    qRegisterMetaType<Status>();
    qRegisterMetaType<TargetStats>();
    qRegisterMetaType<CaptureStatus>();
    qRegisterMetaType<CaptureAction>();
    qRegisterMetaType<CaptureRequest>();
    qRegisterMetaType<CaptureResult>();
    return true;
  }();
  (void)once;
}

}  // namespace

QString check_link_options(const LinkOptions& o) {
  struct Field {
    const char* name;
    int value, min, max;
  };
  const Field fields[] = {
      {"heartbeat_ms", o.heartbeat_ms, 5, 10000},
      {"silence_timeout_ms", o.silence_timeout_ms, 50, 600000},
      {"handshake_timeout_ms", o.handshake_timeout_ms, 100, 600000},
      {"connect_timeout_ms", o.connect_timeout_ms, 100, 600000},
      {"request_timeout_ms", o.request_timeout_ms, 10, 60000},
      {"request_retries", o.request_retries, 0, 100},
      {"frame_timeout_ms", o.frame_timeout_ms, 1, 60000},
      {"run_end_timeout_ms", o.run_end_timeout_ms, 10, 60000},
      {"stats_period_ms", o.stats_period_ms, 0, 600000},
  };
  for (const auto& f : fields)
    if (f.value < f.min || f.value > f.max)
      return QStringLiteral("%1 = %2: allowed %3..%4")
          .arg(QString::fromUtf8(f.name))
          .arg(f.value)
          .arg(f.min)
          .arg(f.max);
  if (o.silence_timeout_ms <= o.heartbeat_ms)
    return QStringLiteral("silence_timeout_ms = %1: must exceed heartbeat_ms (%2)")
        .arg(o.silence_timeout_ms)
        .arg(o.heartbeat_ms);
  return {};
}

TargetLink::TargetLink(QObject* parent)
    : QObject(parent), tick_timer_(this), reconnect_timer_(this), rx_header_(std::make_unique<RxBuffers>()) {
  register_types();
  clock_.start();
  tick_timer_.setInterval(10);
  tick_timer_.setTimerType(Qt::PreciseTimer);
  connect(&tick_timer_, &QTimer::timeout, this, &TargetLink::on_tick);
  reconnect_timer_.setSingleShot(true);
  connect(&reconnect_timer_, &QTimer::timeout, this, [this] {
    if (want_connected_ && state_ == LinkState::disconnected) connect_to(endpoint_, options_);
  });
}

TargetLink::~TargetLink() {
  recorder_.close();
  if (transport_) transport_->close();
}

void TargetLink::set_state(LinkState s, const QString& reason) {
  if (s == state_ && reason.isEmpty()) return;
  state_ = s;
  state_since_ms_ = now_ms();
  emit state_changed(s, reason);
}

void TargetLink::connect_to(const LinkEndpoint& endpoint, const LinkOptions& options) {
  if (transport_) {
    transport_->close();
    transport_.reset();
  }
  endpoint_ = endpoint;
  options_ = options;
  reconnect_timer_.stop();
  if (const QString bad = check_link_options(options); !bad.isEmpty()) {
    want_connected_ = false;
    set_state(LinkState::disconnected, QStringLiteral("invalid link options: %1").arg(bad));
    return;
  }
  want_connected_ = true;
  if (QString why; !load_key(why)) {
    want_connected_ = false;  // retrying cannot help
    set_state(LinkState::disconnected, why);
    return;
  }
  decoder_.set_frame_timeout_us(static_cast<std::uint64_t>(options.frame_timeout_ms) * 1000u);
  transport_ = make_transport(endpoint);
  connect(transport_.get(), &Transport::opened, this, &TargetLink::on_opened);
  connect(transport_.get(), &Transport::received, this, &TargetLink::on_bytes);
  connect(transport_.get(), &Transport::failed, this, [this](const QString& why) { go_down(why); });
  set_state(LinkState::connecting, endpoint.to_string());
  tick_timer_.start();
  transport_->open();
}

void TargetLink::disconnect_from() {
  want_connected_ = false;
  reconnect_timer_.stop();
  if (state_ == LinkState::running)
    send_frame(frame_of(Stop{}));  // best effort: the watchdog is the backstop
  if (state_ != LinkState::disconnected) go_down(QStringLiteral("disconnected by the user"));
}

void TargetLink::go_down(const QString& reason) {
  if (transport_) transport_->close();
  decoder_.reset();
  if (run_active_) finish_run(QStringLiteral("link lost: %1").arg(reason));
  if (op_ != Op::none) fail_op(QStringLiteral("link lost: %1").arg(reason));
  end_capture(QStringLiteral("link lost: %1").arg(reason));
  outstanding_.reset();
  hb_in_flight_.clear();
  reset_stats();
  got_hello_ = got_header_ = auth_done_ = false;
  auth_pending_.clear();
  set_state(LinkState::disconnected, reason);
  if (want_connected_ && options_.auto_reconnect) schedule_reconnect();
}

void TargetLink::schedule_reconnect() {
  reconnect_timer_.start(backoff_ms_);
  backoff_ms_ = std::min(backoff_ms_ * 2, 2000);
}

void TargetLink::on_opened() {
  decoder_.reset();
  last_run_end_ = 0;
  got_hello_ = got_header_ = auth_done_ = false;
  auth_pending_.clear();
  last_rx_ms_ = now_ms();
  set_state(LinkState::handshaking, transport_->describe());
  Hello h;
  h.role = Role::host;
  h.schema_hash = options_.schema_hash_override ? options_.schema_hash_override : schema_hash();
  h.firmware_id.assign("smc-workbench");
  sent_hello_ = h;
  Request r;
  r.frame = frame_of(h);
  r.type = static_cast<std::uint8_t>(MsgType::hello);
  send_request(r);
}

void TargetLink::send_frame(const QByteArray& frame) {
  if (!transport_ || frame.isEmpty() || !transport_->write(frame)) return;
  counters_.bytes_tx += static_cast<std::uint64_t>(frame.size());
  inspector_.record(ByteInspector::Direction::tx, frame, now_ms());
}

void TargetLink::send_request(Request r) {
  r.attempts = 1;
  outstanding_ = r;
  outstanding_since_ms_ = now_ms();
  send_frame(r.frame);
}

void TargetLink::request_done() {
  outstanding_.reset();
}

void TargetLink::on_bytes(const QByteArray& bytes) {
  const qint64 now = now_ms();
  if (state_ == LinkState::ready || state_ == LinkState::running || state_ == LinkState::faulted)
    counters_.rx_gap_max_ms = std::max(counters_.rx_gap_max_ms, static_cast<double>(now - last_rx_ms_));
  last_rx_ms_ = now;
  inspector_.record(ByteInspector::Direction::rx, bytes, now);
  counters_.bytes_rx += static_cast<std::uint64_t>(bytes.size());
  decoder_.feed(std::span(reinterpret_cast<const std::uint8_t*>(bytes.constData()),
                          static_cast<std::size_t>(bytes.size())),
                static_cast<std::uint64_t>(clock_.nsecsElapsed() / 1000),
                [this](const Frame& f) { on_frame(f); });
  update_decoder_counters();
}

void TargetLink::update_decoder_counters() {
  const auto& dc = decoder_.counters();
  counters_.frame_timeouts = dc.timeouts;
  counters_.frames = dc.frames;
  counters_.crc_errors = dc.crc_errors;
  counters_.length_errors = dc.length_errors;
  counters_.resyncs = dc.resyncs;
}

void TargetLink::on_frame(const Frame& frame) {
  if (!transport_ || state_ == LinkState::disconnected || state_ == LinkState::connecting) return;
  const auto deliver = [&](auto& m) {
    if (decode_message(frame, m) == DecodeStatus::ok)
      on_message(m);
    else
      ++counters_.undecodable;
  };
  // Every type a host receives needs an on_message() overload (message_list.h; checked by the
  // compiler); an H->T type or a byte that is no type is undecodable here.
  const bool known = protocol::visit_message(frame.type, [&](auto tag) {
    using M = typename decltype(tag)::type;
    if constexpr (!protocol::kHostReceives<M>) {
      ++counters_.undecodable;
    } else if constexpr (std::is_same_v<M, Telemetry>) {
      deliver(rx_header_->telemetry);  // the two large ones decode into buffers allocated once
    } else if constexpr (std::is_same_v<M, TelemetryHeader>) {
      deliver(rx_header_->header);
    } else if constexpr (std::is_same_v<M, CaptureData>) {
      deliver(rx_header_->capture);
    } else {
      M m;
      deliver(m);
    }
  });
  if (!known) ++counters_.undecodable;
}

void TargetLink::on_message(const Heartbeat& hb) {
  for (qsizetype i = 0; i < hb_in_flight_.size(); ++i)
    if (hb_in_flight_[i].first == hb.counter) {
      counters_.rtt_ms = 1e-6 * static_cast<double>(clock_.nsecsElapsed() - hb_in_flight_[i].second);
      counters_.rtt_max_ms = std::max(counters_.rtt_max_ms, counters_.rtt_ms);
      hb_in_flight_.remove(0, i + 1);
      break;
    }
}

void TargetLink::on_message(const TelemetryHeader& th) {
  channels_.clear();
  scales_.clear();
  for (std::size_t c = 0; c < th.channel_count; ++c) {
    const auto& ch = th.channels[c];
    channels_.push_back({QString::fromUtf8(ch.name.c_str()), QString::fromUtf8(ch.unit.c_str()), ch.scale});
    scales_.push_back(ch.scale);
  }
  got_header_ = true;
  maybe_finish_handshake();
}

void TargetLink::on_message(const PilCommand&) {
  ++counters_.undecodable;  // TargetLink runs no PIL (smc-link's PilClient does): not for it
}

void TargetLink::on_message(const Hello& theirs) {
  if (state_ != LinkState::handshaking) return;
  Hello mine;
  mine.role = Role::host;
  mine.schema_hash = options_.schema_hash_override ? options_.schema_hash_override : schema_hash();
  const HandshakeResult hr = check_hello(mine, theirs);
  if (hr != HandshakeResult::ok) {
    want_connected_ = false;  // retrying cannot help: the two builds disagree
    go_down(QStringLiteral("target refused: %1 (host schema %2, target schema %3, target firmware \"%4\")")
                .arg(QString::fromUtf8(describe(hr)))
                .arg(mine.schema_hash, 8, 16, QLatin1Char('0'))
                .arg(theirs.schema_hash, 8, 16, QLatin1Char('0'))
                .arg(QString::fromUtf8(theirs.firmware_id.c_str())));
    return;
  }
  info_ = TargetInfo{QString::fromUtf8(theirs.firmware_id.c_str()), theirs.tick_Hz, theirs.schema_hash,
                     theirs.protocol_version};
  target_hello_ = theirs;
  got_hello_ = true;
  maybe_finish_handshake();
}

void TargetLink::maybe_finish_handshake() {
  if (state_ != LinkState::handshaking || !got_hello_ || !got_header_ || !auth_done_) return;
  request_done();
  backoff_ms_ = 100;
  hb_in_flight_.clear();
  last_hb_sent_ms_ = -1;
  counters_.rx_gap_max_ms = 0.0;
  reset_stats();
  set_state(LinkState::ready, QStringLiteral("%1, %2 Hz").arg(info_.firmware_id).arg(info_.tick_Hz));
  emit handshake_done(info_, channels_);
}

// --- execution profile -------------------------------------------------------------------------
// GET_STATS goes beside the request queue, like HEARTBEAT, not through it: its answer has a type of
// its own (STATS), and a refusal names it in STATUS.answers, which never equals the outstanding
// request's type, so neither can be taken for the answer to a parameter request or command. Queued,
// it would delay an upload by a round trip every period, and a target that never answers would hold
// the queue for request_retries x request_timeout_ms. It needs no retry of its own: the next poll is
// one, and the poll period is its timeout.

void TargetLink::reset_stats() {
  last_stats_sent_ms_ = -1;
  stats_in_flight_ = false;
  stats_supported_ = true;
  stats_unanswered_ = 0;
  stats_sent_ = 0;
}

void TargetLink::poll_stats(qint64 now_ms) {
  if (stats_in_flight_ && ++stats_unanswered_ == kStatsUnansweredLimit)
    emit stats_unavailable(QStringLiteral("no answer to %1 GET_STATS requests").arg(kStatsUnansweredLimit));
  last_stats_sent_ms_ = now_ms;
  stats_in_flight_ = true;
  ++stats_sent_;
  send_frame(frame_of(GetStats{}));
}

void TargetLink::on_message(const TargetStats& st) {
  stats_in_flight_ = false;
  stats_unanswered_ = 0;
  emit stats_received(st);
}

void TargetLink::on_stats_refused(const Status& st) {
  stats_in_flight_ = false;
  // unknown_message: a target built without the profile; asking again cannot help. Anything else
  // (not_ready after a target restart, ...) is transient: the next poll asks again.
  if (st.result != CommandResult::unknown_message || !stats_supported_) return;
  stats_supported_ = false;
  emit stats_unavailable(
      QStringLiteral("the target does not report its execution profile (%1 answered %2)")
          .arg(QString::fromUtf8(message_name(st.answers)), QString::fromUtf8(describe(st.result))));
}

void TargetLink::on_tick() {
  const qint64 now = now_ms();
  recorder_.flush_if_due(now);
  if (state_ != LinkState::disconnected && state_ != LinkState::connecting) {
    check_run_end_deadline(now);
    check_capture(now);
  }
  switch (state_) {
    case LinkState::disconnected:
      break;
    case LinkState::connecting:
      if (now - state_since_ms_ > options_.connect_timeout_ms)
        go_down(QStringLiteral("no connection to %1 within %2 ms")
                    .arg(endpoint_.to_string())
                    .arg(options_.connect_timeout_ms));
      break;
    case LinkState::handshaking:
      if (now - state_since_ms_ > options_.handshake_timeout_ms) {
        go_down(QStringLiteral("no answer to HELLO within %1 ms (is a target on %2?)")
                    .arg(options_.handshake_timeout_ms)
                    .arg(endpoint_.to_string()));
        return;
      }
      break;
    case LinkState::ready:
    case LinkState::running:
    case LinkState::faulted:
      if (now - last_rx_ms_ > options_.silence_timeout_ms) {
        go_down(QStringLiteral("no data from the target for %1 ms").arg(now - last_rx_ms_));
        return;
      }
      if (heartbeats_enabled_ && (last_hb_sent_ms_ < 0 || now - last_hb_sent_ms_ >= options_.heartbeat_ms)) {
        last_hb_sent_ms_ = now;
        ++hb_counter_;
        hb_in_flight_.push_back({hb_counter_, clock_.nsecsElapsed()});
        if (hb_in_flight_.size() > 32) hb_in_flight_.remove(0);
        send_frame(frame_of(Heartbeat{hb_counter_}));
      }
      if (options_.stats_period_ms > 0 && stats_supported_ &&
          (last_stats_sent_ms_ < 0 || now - last_stats_sent_ms_ >= options_.stats_period_ms))
        poll_stats(now);
      break;
  }
  if (outstanding_ && now - outstanding_since_ms_ > options_.request_timeout_ms &&
      state_ != LinkState::disconnected) {
    // HELLO is repeated until the handshake timeout; other requests a bounded number of times.
    const bool hello = outstanding_->type == static_cast<std::uint8_t>(MsgType::hello);
    if (hello || outstanding_->attempts <= options_.request_retries) {
      ++outstanding_->attempts;
      ++counters_.retransmits;
      outstanding_since_ms_ = now;
      send_frame(outstanding_->frame);
    } else {
      const QString what = QString::fromUtf8(message_name(outstanding_->type));
      const int attempts = outstanding_->attempts;
      outstanding_.reset();
      fail_op(QStringLiteral("no answer to %1 after %2 attempts").arg(what).arg(attempts));
    }
  }
  if (now - last_counters_ms_ >= 200) {
    last_counters_ms_ = now;
    emit counters_changed(counters_);
  }
}

}  // namespace smc::hardware
