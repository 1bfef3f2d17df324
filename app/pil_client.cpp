#include "app/pil_client.h"

#include "hardware/protocol/auth.h"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "hardware/protocol/auth.h"
#include "hardware/protocol/params.h"
#include "hardware/protocol/schema.h"

namespace smc::app {

using protocol::MsgType;

namespace {

using Clock = std::chrono::steady_clock;

int open_tcp(const std::string& host, const std::string& port, int timeout_ms, std::string& err) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  if (const int rc = getaddrinfo(host.c_str(), port.c_str(), &hints, &res); rc != 0) {
    err = "cannot resolve " + host + ": " + gai_strerror(rc);
    return -1;
  }
  int fd = -1;
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  // A target started just before (scripts/qemu-target) may not listen yet: retry until the deadline.
  while (fd < 0 && Clock::now() < deadline) {
    for (addrinfo* a = res; a; a = a->ai_next) {
      fd = socket(a->ai_family, a->ai_socktype, a->ai_protocol);
      if (fd < 0) continue;
      if (connect(fd, a->ai_addr, a->ai_addrlen) == 0) break;
      close(fd);
      fd = -1;
    }
    if (fd < 0) usleep(50000);
  }
  freeaddrinfo(res);
  if (fd < 0) {
    err = "cannot connect to " + host + ":" + port + ": " + std::strerror(errno);
    return -1;
  }
  const int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);  // one small frame per tick
  return fd;
}

int open_serial(const std::string& path, std::string& err) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) {
    err = "cannot open " + path + ": " + std::strerror(errno);
    return -1;
  }
  termios t{};
  if (tcgetattr(fd, &t) == 0) {
    cfmakeraw(&t);
    tcsetattr(fd, TCSANOW, &t);
  }
  return fd;
}

}  // namespace

PilClient::~PilClient() {
  if (fd_ >= 0) {
    if (running_) stop();
    close(fd_);
  }
}

bool PilClient::fail(const std::string& why) {
  if (error_.empty()) error_ = why;
  return false;
}

bool PilClient::open(const std::string& endpoint, int timeout_ms) {
  std::string text = endpoint;
  if (text.rfind("tcp://", 0) == 0) text = text.substr(6);
  const auto colon = text.rfind(':');
  std::string err;
  if (text.rfind('/', 0) == 0) {  // a device path, with an optional @baud (a pty ignores it)
    fd_ = open_serial(text.substr(0, text.find('@')), err);
  } else if (colon != std::string::npos) {
    fd_ = open_tcp(text.substr(0, colon), text.substr(colon + 1), timeout_ms, err);
  } else {
    err = "endpoint '" + endpoint + "' is neither host:port nor a device path";
  }
  return fd_ >= 0 || fail(err);
}

bool PilClient::send_frame(const std::uint8_t* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd_, data, n);
    if (w > 0) {
      data += w;
      n -= static_cast<std::size_t>(w);
    } else if (w < 0 && (errno == EAGAIN || errno == EINTR)) {
      pollfd p{fd_, POLLOUT, 0};
      poll(&p, 1, 100);
    } else {
      return fail(std::string("link write failed: ") + std::strerror(errno));
    }
  }
  return true;
}

template <typename M>
bool PilClient::send(const M& m) {
  std::array<std::uint8_t, protocol::kMaxFrameSize> out;
  const std::size_t n = protocol::encode_message(m, out);
  return n > 0 && send_frame(out.data(), n);
}

bool PilClient::wait_for(MsgType type, protocol::Frame& out, int timeout_ms, std::uint8_t answers,
                         std::uint8_t request) {
  const auto deadline = Clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    for (std::size_t k = 0; k < pending_.size(); ++k) {
      const auto& f = pending_[k];
      const auto t = static_cast<MsgType>(f[0]);
      const protocol::Frame frame{f[0], std::span<const std::uint8_t>(f.data() + 1, f.size() - 1)};
      if (t == MsgType::status) {
        protocol::Status st;
        if (protocol::decode_message(frame, st) == protocol::DecodeStatus::ok) {
          if (st.answers == 0 && st.state == protocol::TargetState::faulted) {
            pending_.clear();
            return fail(std::string("the target faulted: ") + protocol::describe(st.fault));
          }
          if (type == MsgType::status && (answers == 0 || st.answers == answers)) {
            held_ = f;
            pending_.erase(pending_.begin() + static_cast<long>(k));
            out =
                protocol::Frame{held_[0], std::span<const std::uint8_t>(held_.data() + 1, held_.size() - 1)};
            return true;
          }
          if (request != 0 && st.answers == request && type != MsgType::status) {
            pending_.clear();
            return fail(std::string(protocol::message_name(request)) + " refused: " +
                        protocol::describe(st.result) + " (target " + protocol::describe(st.state) + ")");
          }
        }
      } else if (t == type) {
        held_ = f;
        pending_.erase(pending_.begin() + static_cast<long>(k));
        out = protocol::Frame{held_[0], std::span<const std::uint8_t>(held_.data() + 1, held_.size() - 1)};
        return true;
      }
    }
    pending_.clear();  // telemetry, heartbeat echoes: not for this client
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0)
      return fail(std::string("no ") + protocol::message_name(static_cast<std::uint8_t>(type)) +
                  " from the target within " + std::to_string(timeout_ms) + " ms");
    pollfd p{fd_, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left)) <= 0) continue;
    std::array<std::uint8_t, 4096> buf;
    const ssize_t r = ::read(fd_, buf.data(), buf.size());
    if (r == 0) return fail("the target closed the link");
    if (r < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      return fail(std::string("link read failed: ") + std::strerror(errno));
    }
    decoder_.feed(std::span<const std::uint8_t>(buf.data(), static_cast<std::size_t>(r)),
                  [&](const protocol::Frame& f) {
                    std::vector<std::uint8_t> v(1 + f.payload.size());
                    v[0] = f.type;
                    std::copy(f.payload.begin(), f.payload.end(), v.begin() + 1);
                    pending_.push_back(std::move(v));
                  });
  }
}

bool PilClient::handshake() {
  protocol::Hello mine;
  mine.role = protocol::Role::host;
  mine.schema_hash = protocol::schema_hash();
  mine.firmware_id.assign("smc-link pil");
  protocol::Frame f;
  // A target that printed its ready line before it listened (QEMU) may miss the first HELLO.
  for (int attempt = 0; attempt < 5; ++attempt) {
    if (!send(mine)) return false;
    error_.clear();
    if (wait_for(MsgType::hello, f, 1000)) break;
    if (attempt == 4) return false;
  }
  if (protocol::decode_message(f, theirs_) != protocol::DecodeStatus::ok)
    return fail("the target's HELLO is malformed");
  if (const auto r = protocol::check_hello(mine, theirs_); r != protocol::HandshakeResult::ok)
    return fail(std::string("handshake refused: ") + protocol::describe(r));
  // A v3 target says after its HELLO whether control needs an authenticated session; this client
  // has no key (authentication is TargetLink's), so it says so instead of failing on each command.
  protocol::AuthChallenge challenge;
  if (wait_for(MsgType::auth_challenge, f, 1000) &&
      protocol::decode_message(f, challenge) == protocol::DecodeStatus::ok &&
      (challenge.flags & (protocol::kAuthKey | protocol::kAuthRequired)) != 0)
    return fail("the target requires an authenticated session, which smc-link pil does not support");
  handshaken_ = true;
  return true;
}

bool PilClient::start(const model::Scenario& s) {
  if (fd_ < 0) return fail("not connected");
  if (!handshaken_ && !handshake()) return false;
  // Upload every parameter the run depends on, each read back (the drive's estimates resolved as
  // the host's simulation resolves them).
  protocol::ParamSet want{s.gains, model::effective_drive(s), s.reference, s.ident, s.excite};
  for (std::size_t t = 0; t < protocol::kParamTableCount; ++t) {
    const auto table = static_cast<protocol::ParamTable>(t);
    for (std::uint16_t row = 0; row < protocol::param_table_size(table); ++row) {
      const protocol::ParamId id{table, row};
      double value = 0;
      protocol::read_param(want, id, value);
      if (table == protocol::ParamTable::reference) continue;  // SET_REFERENCE sends them all at once
      if (!send(protocol::ParamWrite{id, value})) return false;
      protocol::Frame f;
      if (!wait_for(MsgType::param_value, f, 2000, 0, static_cast<std::uint8_t>(MsgType::param_write)))
        return false;
      protocol::ParamValue pv;
      if (protocol::decode_message(f, pv) != protocol::DecodeStatus::ok) return fail("malformed PARAM_VALUE");
      const auto* spec = protocol::param_spec(id);
      const bool same = pv.value == value || static_cast<float>(pv.value) == static_cast<float>(value) ||
                        (std::isinf(value) && pv.value == value);
      if (pv.status != protocol::ParamStatus::ok || !same)
        return fail(std::string("the target refused ") + (spec ? spec->key : "?") + " = " +
                    std::to_string(value) + ": " + protocol::describe(pv.status) + " (holds " +
                    std::to_string(pv.value) + ")");
    }
  }
  const auto expect_ok = [&](MsgType type) {
    protocol::Frame f;
    if (!wait_for(MsgType::status, f, 2000, static_cast<std::uint8_t>(type))) return false;
    protocol::Status st;
    if (protocol::decode_message(f, st) != protocol::DecodeStatus::ok) return fail("malformed STATUS");
    if (st.result != protocol::CommandResult::ok)
      return fail(std::string(protocol::message_name(static_cast<std::uint8_t>(type))) +
                  " refused: " + protocol::describe(st.result));
    return true;
  };
  if (!send(protocol::SelectController{s.controller}) || !expect_ok(MsgType::select_controller)) return false;
  protocol::SetReference ref;
  ref.params = s.reference;
  if (!send(ref) || !expect_ok(MsgType::set_reference)) return false;
  protocol::StartRun run;
  run.mode = protocol::RunMode::pil;
  if (!send(run) || !expect_ok(MsgType::start_run)) return false;
  running_ = true;
  step_ = 0;
  rtt_us_.clear();
  return true;
}

bool PilClient::step(const control::DriveSensors& in, Out& out, std::string& why) {
  const auto t0 = Clock::now();
  protocol::PilSensors m;
  m.step = step_;
  m.i_ds_A = static_cast<float>(in.i_ds_A);
  m.i_qs_A = static_cast<float>(in.i_qs_A);
  m.theta_rad = static_cast<float>(in.theta_rad);
  m.omega_rad_per_s = static_cast<float>(in.omega_rad_per_s);
  m.v_dc_V = static_cast<float>(in.v_dc_V);
  protocol::Frame f;
  protocol::PilCommand c;
  if (!send(m) || !wait_for(MsgType::pil_command, f, step_timeout_ms, 0,
                            static_cast<std::uint8_t>(MsgType::pil_sensors))) {
    why = error_;
    return false;
  }
  if (protocol::decode_message(f, c) != protocol::DecodeStatus::ok || c.step != step_) {
    fail("PIL_COMMAND for step " + std::to_string(c.step) + " while waiting for " + std::to_string(step_));
    why = error_;
    return false;
  }
  rtt_us_.push_back(static_cast<float>(std::chrono::duration<double, std::micro>(Clock::now() - t0).count()));
  ++step_;
  out.v_ds_V = c.v_ds_V;
  out.v_qs_V = c.v_qs_V;
  out.i_qse_ref_A = c.i_qse_ref_A;
  out.s_rad_per_s = c.s_rad_per_s;
  out.i_qse_A = c.i_qse_A;
  out.i_dse_A = c.i_dse_A;
  out.v_dse_V = c.v_dse_V;
  out.v_qse_V = c.v_qse_V;
  out.current_limited = (c.flags & protocol::kPilCurrentLimited) != 0;
  out.voltage_limited = (c.flags & protocol::kPilVoltageLimited) != 0;
  if ((c.flags & protocol::kPilTripped) != 0) {
    why = "the target's watchdog tripped";
    return false;
  }
  return true;
}

bool PilClient::stop() {
  if (!running_) return true;
  running_ = false;
  if (!send(protocol::Stop{})) return false;
  protocol::Frame f;
  return wait_for(MsgType::status, f, 2000, static_cast<std::uint8_t>(MsgType::stop));
}

}  // namespace smc::app
