#include "app/target_io.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <iostream>

namespace smc::app {

namespace {

volatile std::sig_atomic_t g_stop = 0;

extern "C" void on_signal(int) {
  g_stop = 1;
}

std::uint64_t mono_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000u + static_cast<std::uint64_t>(ts.tv_nsec) / 1000u;
}

void sleep_us(std::uint64_t us) {
  timespec ts{static_cast<time_t>(us / 1000000u), static_cast<long>((us % 1000000u) * 1000u)};
  while (nanosleep(&ts, &ts) != 0 && errno == EINTR && !g_stop) {
  }
}

speed_t termios_speed(std::uint64_t baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 2000000:
      return B2000000;
    case 3000000:
      return B3000000;
    case 4000000:
      return B4000000;
    default:
      return B0;
  }
}

int open_serial(const std::string& path, std::uint64_t baud) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) {
    std::cerr << "smc-target: cannot open " << path << ": " << std::strerror(errno) << "\n";
    return -1;
  }
  termios t{};
  if (tcgetattr(fd, &t) == 0) {  // not a tty (e.g. a FIFO in a test): used as it is
    cfmakeraw(&t);
    t.c_cflag |= CLOCAL | CREAD;
    if (const speed_t s = termios_speed(baud); s != B0) cfsetspeed(&t, s);
    if (tcsetattr(fd, TCSANOW, &t) != 0)
      std::cerr << "smc-target: warning: cannot set raw mode on " << path << ": " << std::strerror(errno)
                << "\n";
  }
  return fd;
}

// Listens on address:port; prints the ready line with the actual port. -1 on failure.
int open_listener(const std::string& address, int port) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* res = nullptr;
  const std::string port_text = std::to_string(port);
  if (const int e = getaddrinfo(address.c_str(), port_text.c_str(), &hints, &res); e != 0) {
    std::cerr << "smc-target: cannot resolve " << address << ": " << gai_strerror(e) << "\n";
    return -1;
  }
  int fd = -1;
  for (addrinfo* a = res; a != nullptr && fd < 0; a = a->ai_next) {
    fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    const int one = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (::bind(fd, a->ai_addr, a->ai_addrlen) != 0 || ::listen(fd, 4) != 0) {
      std::cerr << "smc-target: cannot listen on " << address << ":" << port << ": " << std::strerror(errno)
                << "\n";
      ::close(fd);
      fd = -1;
    }
  }
  freeaddrinfo(res);
  if (fd < 0) return -1;
  sockaddr_storage ss{};
  socklen_t len = sizeof ss;
  getsockname(fd, reinterpret_cast<sockaddr*>(&ss), &len);
  std::array<char, NI_MAXHOST> host{};
  std::array<char, NI_MAXSERV> serv{};
  getnameinfo(reinterpret_cast<sockaddr*>(&ss), len, host.data(), host.size(), serv.data(), serv.size(),
              NI_NUMERICHOST | NI_NUMERICSERV);
  std::cerr << "smc-target: listening on " << host.data() << ":" << serv.data() << std::endl;
  return fd;
}

const char* state_name(protocol::TargetState s) {
  return protocol::describe(s);
}

}  // namespace

void FrameRing::push(std::span<const std::uint8_t> frame) {
  if (frame.empty()) return;
  const std::size_t cap = buf_.size();
  const std::size_t tail = (head_ + size_) % cap;
  const std::size_t first = std::min(frame.size(), cap - tail);
  std::copy_n(frame.begin(), first, buf_.begin() + static_cast<std::ptrdiff_t>(tail));
  std::copy(frame.begin() + static_cast<std::ptrdiff_t>(first), frame.end(), buf_.begin());
  size_ += frame.size();
  lengths_.push_back(static_cast<std::uint16_t>(frame.size()));
}

std::size_t FrameRing::pop_length() {
  while (!lengths_.empty()) {
    const std::uint16_t n = lengths_.front();
    lengths_.pop_front();
    if ((n & kDiscarded) == 0) return n;
    consume(n & ~kDiscarded);
  }
  return 0;
}

std::size_t FrameRing::discard_oldest(std::size_t keep, std::size_t& kept) {
  std::size_t queued = 0;
  kept = 0;
  for (const std::uint16_t n : lengths_)
    if ((n & kDiscarded) == 0) {
      queued += n;
      ++kept;
    }
  std::size_t discarded = 0;
  for (auto it = lengths_.begin(); it != lengths_.end() && queued > keep; ++it) {
    if ((*it & kDiscarded) != 0) continue;
    queued -= *it;
    *it = static_cast<std::uint16_t>(*it | kDiscarded);
    ++discarded;
    --kept;
  }
  return discarded;
}

std::span<const std::uint8_t> FrameRing::front() const {
  return {buf_.data() + head_, std::min(size_, buf_.size() - head_)};
}

void FrameRing::consume(std::size_t n) {
  n = std::min(n, size_);
  head_ = (head_ + n) % buf_.size();
  size_ -= n;
  if (size_ == 0) head_ = 0;
}

void FrameRing::clear() {
  head_ = 0;
  size_ = 0;
  lengths_ = {};  // releases the deque's blocks, not only its elements
}

namespace {

// The unsolicited STATUS (answers 0) that ends every run.
bool is_end_of_run(std::span<const std::uint8_t> frame) {
  if (frame.size() < protocol::kFrameOverhead ||
      frame[2] != static_cast<std::uint8_t>(protocol::MsgType::status))
    return false;
  protocol::Status s;
  const protocol::Frame f{frame[2],
                          frame.subspan(protocol::kHeaderSize, frame.size() - protocol::kFrameOverhead)};
  return protocol::decode_message(f, s) == protocol::DecodeStatus::ok && s.answers == 0;
}

}  // namespace

OutputQueue::OutputQueue(std::size_t telemetry_capacity_bytes, double drop_pct, double corrupt_pct,
                         std::uint64_t seed, std::size_t end_of_run_keep_bytes)
    : end_keep_(end_of_run_keep_bytes),
      drop_p_(drop_pct / 100.0),
      corrupt_p_(corrupt_pct / 100.0),
      rng_(seed),
      replies_(kReplyCapacity),
      telemetry_(std::max(telemetry_capacity_bytes, protocol::kMaxFrameSize)) {}

bool OutputQueue::write(std::span<const std::uint8_t> frame, bool droppable) {
  if (!droppable && is_end_of_run(frame)) {
    // The run's last frames go in order (its telemetry, then this STATUS: the host stops reading
    // telemetry there), but a link that is behind drops its oldest telemetry so the STATUS waits for
    // at most end_keep_ bytes besides the frame in progress.
    std::size_t kept = 0;
    telemetry_trimmed_ += telemetry_.discard_oldest(end_keep_, kept);
    barrier_ = kept;
  }
  FrameRing& ring = droppable ? telemetry_ : replies_;
  if (!ring.fits(frame.size()) || frame.size() > scratch_.size()) {
    ++(droppable ? frames_dropped_full_ : replies_refused_);  // whole frame: never a torn one
    return false;
  }
  if (drop_p_ <= 0.0 && corrupt_p_ <= 0.0) {
    ring.push(frame);
    return true;
  }
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> pattern(1, 255);
  std::size_t n = 0;
  for (std::uint8_t b : frame) {
    if (drop_p_ > 0.0 && u(rng_) < drop_p_) {
      ++bytes_dropped_;
      continue;
    }
    if (corrupt_p_ > 0.0 && u(rng_) < corrupt_p_) {
      b = static_cast<std::uint8_t>(b ^ pattern(rng_));
      ++bytes_corrupted_;
    }
    scratch_[n++] = b;
  }
  ring.push(std::span<const std::uint8_t>(scratch_.data(), n));
  return true;
}

std::span<const std::uint8_t> OutputQueue::pending() {
  if (current_left_ == 0) {  // between frames: a reply goes first, unless the run's last
    // telemetry must go before it (the barrier)
    if (barrier_ > 0 && !telemetry_.has_frame()) barrier_ = 0;
    current_ = replies_.has_frame() && barrier_ == 0 ? &replies_
               : telemetry_.has_frame()              ? &telemetry_
                                                     : nullptr;
    if (current_ == nullptr) return {};
    current_left_ = current_->pop_length();
    if (current_left_ == 0) return pending();  // only discarded frames were left: now a reply may go
    if (current_ == &telemetry_ && barrier_ > 0) --barrier_;
  }
  const auto bytes = current_->front();
  return bytes.first(std::min(bytes.size(), current_left_));
}

void OutputQueue::consume(std::size_t n) {
  if (current_ == nullptr) return;
  n = std::min(n, current_left_);
  current_->consume(n);
  current_left_ -= n;
  if (current_ == &replies_) reply_bytes_sent_ += n;
}

std::size_t OutputQueue::input_allowance() const {
  const std::size_t reserve = kMaxReplyBytesPerFrame;
  const std::size_t free = reply_free();
  return free > reserve ? (free - reserve) / kReplyBytesPerInputByte : 0;
}

void OutputQueue::clear() {
  replies_.clear();
  telemetry_.clear();
  current_ = nullptr;
  current_left_ = 0;
  barrier_ = 0;
}

int run_target_link(const LinkOptions& o, target::TargetSession& session, OutputQueue& queue,
                    double tick_Hz) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGPIPE, SIG_IGN);  // a vanished TCP peer is an EPIPE, handled below

  const bool tcp = o.serial_path.empty();
  int listen_fd = -1;
  int fd = -1;  // the link: the serial device, or the connected client
  if (tcp) {
    listen_fd = open_listener(o.bind_address, o.tcp_port);
    if (listen_fd < 0) return kExitIoError;
  } else {
    fd = open_serial(o.serial_path, o.baud);
    if (fd < 0) return kExitIoError;
    std::cerr << "smc-target: ready on " << o.serial_path << std::endl;
  }

  const double rate_per_us = tick_Hz * o.speed / 1e6;  // ticks due per wall µs
  const auto max_catch_up = static_cast<std::uint64_t>(tick_Hz * o.speed * 0.050) + 1;  // 50 ms
  const double bytes_per_us = static_cast<double>(o.baud) / 10.0 / 1e6;
  const double max_tokens =
      std::max(static_cast<double>(protocol::kMaxFrameSize), 0.010 * bytes_per_us * 1e6);
  double tokens = max_tokens;

  const std::uint64_t origin_us = mono_us();
  // Ticks due at wall time t: (t - origin) * tick_Hz * speed. ticks_done counts the ticks run or
  // skipped (a hiccup beyond 50 ms, a stall), so the session's tick counter may lag wall time.
  const auto due_ticks = [&](std::uint64_t t) {
    return static_cast<std::uint64_t>(static_cast<double>(t - origin_us) * rate_per_us);
  };
  std::uint64_t ticks_done = 0;
  std::uint64_t last_us = origin_us;
  std::uint64_t runs_seen = session.counters().runs;
  std::uint64_t run_start_us = 0;
  bool running = false;
  bool stalled_this_run = false;
  bool close_armed = false;  // --close-after-ms counts from the last run start, ended or not
  std::array<std::uint8_t, 4096> rx{};
  // The last time the replies were empty or moved: a TCP client they wait on too long is not reading.
  std::uint64_t replies_moved_us = origin_us;
  std::uint64_t reply_bytes_seen = 0;

  std::uint64_t client_since_us = 0;  // when the client connected
  std::uint64_t last_rx_us = 0;       // its last byte (or the connection)
  const auto drop_client = [&](const char* why) {
    std::cerr << "smc-target: client disconnected (" << why << ")" << std::endl;
    ::close(fd);
    fd = -1;
    session.on_link_lost();
    queue.clear();
  };

  while (!g_stop) {
    std::uint64_t now = mono_us();

    // Run state changes, as seen from here (a START_RUN arrives through on_bytes).
    if (session.counters().runs != runs_seen) {
      runs_seen = session.counters().runs;
      run_start_us = now;
      stalled_this_run = false;
      close_armed = o.close_after_ms >= 0;
      std::cerr << "smc-target: run " << runs_seen << " started at tick " << session.tick() << std::endl;
    }
    const bool running_now = session.state() == protocol::TargetState::running;
    if (running && !running_now)
      std::cerr << "smc-target: run " << runs_seen << " ended: " << state_name(session.state()) << " ("
                << protocol::describe(session.fault()) << ") after " << session.run_ticks() << " ticks"
                << std::endl;
    running = running_now;

    // Fault injection relative to the run's start.
    if (close_armed && now - run_start_us >= static_cast<std::uint64_t>(o.close_after_ms) * 1000u) {
      std::cerr << "smc-target: closing the link " << o.close_after_ms
                << " ms after the run start (--close-after-ms)" << std::endl;
      if (fd >= 0) ::close(fd);
      if (listen_fd >= 0) ::close(listen_fd);
      return kExitClosedAfter;
    }
    if (running && o.stall_at_ms >= 0 && !stalled_this_run &&
        now - run_start_us >= static_cast<std::uint64_t>(o.stall_at_ms) * 1000u) {
      stalled_this_run = true;
      std::cerr << "smc-target: stalling for " << o.stall_for_ms << " ms (--stall-ms-at)" << std::endl;
      sleep_us(static_cast<std::uint64_t>(o.stall_for_ms) * 1000u);
      now = mono_us();
      // Frozen: the stalled ticks are not caught up (the simulated clock paused with the process).
      ticks_done = std::max(ticks_done, due_ticks(now));
      last_us = now;
      replies_moved_us = now;  // the stall held the replies, not the client
      std::cerr << "smc-target: stall over" << std::endl;
      // On to I/O before ticking: what the host sent meanwhile is read first.
    } else {
      // 1. The ticks due by now (at most 50 ms of them: a longer hiccup is not caught up).
      const std::uint64_t due = due_ticks(now);
      if (due > ticks_done + max_catch_up) ticks_done = due - max_catch_up;
      while (ticks_done < due && !g_stop) {
        session.on_tick(now);
        ++ticks_done;
      }
    }

    if (queue.reply_bytes() == 0 || queue.reply_bytes_sent() != reply_bytes_seen) {
      reply_bytes_seen = queue.reply_bytes_sent();
      replies_moved_us = now;
    } else if (fd >= 0 && tcp &&
               now - replies_moved_us >= static_cast<std::uint64_t>(kStuckReplyMs) * 1000u) {
      queue.count_client_dropped();
      drop_client("not reading: its replies did not move for 1000 ms");
      replies_moved_us = now;
    }
    // A client may not hold the only connection without a handshake, or silently between runs.
    if (fd >= 0 && tcp && !session.handshake_complete() && o.handshake_timeout_ms > 0 &&
        now - client_since_us >= static_cast<std::uint64_t>(o.handshake_timeout_ms) * 1000u) {
      const std::string why =
          "no complete handshake within " + std::to_string(o.handshake_timeout_ms) + " ms";
      drop_client(why.c_str());
    } else if (fd >= 0 && tcp && !running && o.idle_timeout_ms > 0 &&
               now - last_rx_us >= static_cast<std::uint64_t>(o.idle_timeout_ms) * 1000u) {
      const std::string why = "idle: no byte for " + std::to_string(o.idle_timeout_ms) + " ms";
      drop_client(why.c_str());
    }

    // 2. I/O: wait for input, room to write, a client, or the next millisecond.
    if (o.baud > 0) {
      tokens = std::min(max_tokens, tokens + static_cast<double>(now - last_us) * bytes_per_us);
    }
    last_us = now;
    std::array<pollfd, 2> pfds{};
    nfds_t n = 0;
    if (fd >= 0) {
      pfds[n].fd = fd;
      // Not polled for input it may not read (else poll returns at once, and the loop spins).
      if (queue.input_allowance() > 0) pfds[n].events = POLLIN;
      if (queue.size() > 0 && (o.baud == 0 || tokens >= 1.0)) pfds[n].events |= POLLOUT;
      ++n;
    } else if (listen_fd >= 0) {
      pfds[n].fd = listen_fd;
      pfds[n].events = POLLIN;
      ++n;
    }
    const int ready = ::poll(pfds.data(), n, 1);
    if (ready < 0) {
      if (errno == EINTR) continue;
      std::cerr << "smc-target: poll: " << std::strerror(errno) << "\n";
      return kExitIoError;
    }
    now = mono_us();
    if (ready == 0 || n == 0) continue;
    const short re = pfds[0].revents;

    if (fd < 0) {  // the listener
      if (re & POLLIN) {
        sockaddr_storage peer{};
        socklen_t len = sizeof peer;
        const int c =
            ::accept4(listen_fd, reinterpret_cast<sockaddr*>(&peer), &len, SOCK_CLOEXEC | SOCK_NONBLOCK);
        if (c >= 0) {
          const int one = 1;
          setsockopt(c, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
          fd = c;
          queue.clear();
          client_since_us = last_rx_us = mono_us();
          std::array<char, NI_MAXHOST> host{};
          std::array<char, NI_MAXSERV> serv{};
          getnameinfo(reinterpret_cast<sockaddr*>(&peer), len, host.data(), host.size(), serv.data(),
                      serv.size(), NI_NUMERICHOST | NI_NUMERICSERV);
          std::cerr << "smc-target: client connected from " << host.data() << ":" << serv.data() << std::endl;
        }
      }
      continue;
    }

    // Input is read only as far as its replies are sure to fit: a client that sends without
    // reading backs up in its own socket (or the serial line), not in this process.
    const std::size_t allowance = std::min(rx.size(), queue.input_allowance());
    if ((re & (POLLHUP | POLLERR)) || ((re & POLLIN) && allowance > 0)) {
      const ssize_t got = ::read(fd, rx.data(), std::max<std::size_t>(allowance, 1));
      if (got > 0) {
        last_rx_us = now;
        session.on_bytes(std::span<const std::uint8_t>(rx.data(), static_cast<std::size_t>(got)), now);
      } else if (got == 0 || (errno != EAGAIN && errno != EINTR) || (re & POLLHUP)) {
        // POLLHUP without data (a pty whose other side is gone) must not spin on EAGAIN.
        const char* why = got == 0                            ? "end of stream"
                          : (re & POLLHUP) && errno == EAGAIN ? "hang-up"
                                                              : std::strerror(errno);
        if (tcp) {
          drop_client(why);
          continue;
        }
        std::cerr << "smc-target: serial link lost: " << why << "\n";
        ::close(fd);
        return kExitIoError;
      }
    }
    if ((re & POLLOUT) && queue.size() > 0) {
      // One frame's bytes at most per write: a reply queued meanwhile goes next.
      auto out = queue.pending();
      if (o.baud > 0) out = out.first(std::min(out.size(), static_cast<std::size_t>(tokens)));
      const ssize_t put = ::write(fd, out.data(), out.size());
      if (put > 0) {
        queue.consume(static_cast<std::size_t>(put));
        if (o.baud > 0) tokens -= static_cast<double>(put);
      } else if (put < 0 && errno != EAGAIN && errno != EINTR) {
        if (tcp) {
          drop_client(std::strerror(errno));
          continue;
        }
        std::cerr << "smc-target: serial write: " << std::strerror(errno) << "\n";
        ::close(fd);
        return kExitIoError;
      }
    }
  }
  std::cerr << "smc-target: stopping (signal)" << std::endl;
  if (fd >= 0) ::close(fd);
  if (listen_fd >= 0) ::close(listen_fd);
  return kExitOk;
}

}  // namespace smc::app
