#include "link/tcp.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <system_error>

#include "common/error.h"
#include "common/interrupt.h"

namespace rvd::link {

namespace {

using Clock = std::chrono::steady_clock;

std::string error_text(int err) {
  return std::generic_category().message(err);
}

std::string ms_text(Millis t) {
  return std::to_string(t.count()) + " ms";
}

std::string address_text(const sockaddr_in& a) {
  char ip[INET_ADDRSTRLEN] = "?";
  inet_ntop(AF_INET, &a.sin_addr, ip, sizeof ip);
  return std::string(ip) + ":" + std::to_string(ntohs(a.sin_port));
}

sockaddr_in make_address(const std::string& host, std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1) {
    throw RuntimeError("link tcp: '" + host + "' is not a numeric IPv4 address");
  }
  return a;
}

// Waits until fd is ready for `events` or the deadline passes; false on
// timeout. Ready includes error and hang-up, which the following call reports.
bool wait_ready(int fd, short events, Clock::time_point deadline, const std::string& context) {
  for (;;) {
    // At or past the deadline this still polls once without waiting, so
    // what is already there is seen.
    const auto left =
        std::max<Millis::rep>(0, std::chrono::ceil<Millis>(deadline - Clock::now()).count());
    pollfd p{fd, events, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::min<Millis::rep>(left, 1 << 30)));
    if (r > 0) return true;
    if (r < 0 && errno != EINTR) {
      throw RuntimeError("link tcp: poll failed " + context + " (" + error_text(errno) + ")");
    }
    // A signal that asks the program to stop ends the wait (Interrupted);
    // any other only wakes it.
    if (r < 0) throw_if_interrupted(context);
    if (r == 0 && left == 0) return false;
    // Otherwise interrupted or woken early: wait for the time left.
  }
}

void close_fd(int& fd) noexcept {
  if (fd >= 0) {
    ::close(fd);  // nothing useful to do on failure: the descriptor is gone either way
    fd = -1;
  }
}

// Options of a connected socket: TCP_NODELAY, and blocking mode, so that
// recv() can wait (every send passes MSG_DONTWAIT itself).
void configure_connected(int fd) {
  const int one = 1;
  if (::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one) != 0) {
    throw RuntimeError("link tcp: cannot set TCP_NODELAY (" + error_text(errno) + ")");
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) {
    throw RuntimeError("link tcp: cannot make the socket blocking (" + error_text(errno) + ")");
  }
}

}  // namespace

// --- TcpConnection -----------------------------------------------------------

TcpConnection::TcpConnection(int fd, std::string peer) : fd_(fd), peer_(std::move(peer)) {}

TcpConnection::TcpConnection(TcpConnection&& other) noexcept
    : fd_(other.fd_), peer_(std::move(other.peer_)), armed_receive_ms_(other.armed_receive_ms_) {
  other.fd_ = -1;
}

TcpConnection& TcpConnection::operator=(TcpConnection&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = other.fd_;
    peer_ = std::move(other.peer_);
    armed_receive_ms_ = other.armed_receive_ms_;
    other.fd_ = -1;
  }
  return *this;
}

TcpConnection::~TcpConnection() {
  close();
}

void TcpConnection::close() noexcept {
  close_fd(fd_);
}

void TcpConnection::send_all(std::span<const std::uint8_t> bytes, Millis timeout,
                             std::string_view what) {
  if (fd_ < 0) throw RuntimeError("link tcp: cannot send " + std::string(what) + ": not connected");
  const auto deadline = Clock::now() + timeout;
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    // MSG_NOSIGNAL: a closed peer must be an error here, not SIGPIPE.
    const ssize_t n =
        ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (!wait_ready(fd_, POLLOUT, deadline, "sending " + std::string(what))) {
        throw RuntimeError("link tcp: timed out after " + ms_text(timeout) + " sending " +
                           std::string(what) + " to " + peer_ + " (" + std::to_string(sent) +
                           " of " + std::to_string(bytes.size()) + " bytes sent)");
      }
      continue;
    }
    throw RuntimeError("link tcp: connection to " + peer_ + " lost while sending " +
                       std::string(what) + " (" + error_text(errno) + ")");
  }
}

std::size_t TcpConnection::receive_some(std::span<std::uint8_t> buffer, Millis timeout,
                                        std::string_view what) {
  return receive_until(buffer, Clock::now() + timeout, timeout, what);
}

std::size_t TcpConnection::receive_until(std::span<std::uint8_t> buffer,
                                         std::chrono::steady_clock::time_point deadline,
                                         Millis timeout, std::string_view what) {
  if (fd_ < 0) {
    throw RuntimeError("link tcp: cannot wait for " + std::string(what) + ": not connected");
  }
  if (buffer.empty()) throw RuntimeError("link tcp: receive into an empty buffer");
  for (;;) {
    // The wait left, rounded up to whole ms: on a step exchange with a fixed
    // timeout this is the same value call after call, so the option is set
    // once. A wait that ends early (the kernel's timer granularity) or finds
    // the socket non-blocking is finished with poll() below.
    const auto left_ms = std::chrono::ceil<Millis>(deadline - Clock::now()).count();
    int flags = MSG_DONTWAIT;  // at or past the deadline: take only what is there
    if (left_ms > 0) {
      if (left_ms != armed_receive_ms_) {
        const timeval tv{static_cast<time_t>(left_ms / 1000),
                         static_cast<suseconds_t>(left_ms % 1000 * 1000)};
        if (::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv) != 0) {
          throw RuntimeError("link tcp: cannot set the receive timeout (" + error_text(errno) +
                             ")");
        }
        armed_receive_ms_ = left_ms;
      }
      flags = 0;
    }
    const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), flags);
    if (n > 0) return static_cast<std::size_t>(n);
    if (n == 0) {
      throw RuntimeError("link tcp: " + peer_ + " closed the connection while we waited for " +
                         std::string(what));
    }
    if (errno == EINTR) {
      // SO_RCVTIMEO makes recv() return EINTR on any handled signal.
      if (interrupt_requested()) throw_if_interrupted("waiting for " + std::string(what));
      continue;
    }
    if (errno == EAGAIN || errno == EWOULDBLOCK) {
      if (!wait_ready(fd_, POLLIN, deadline, "waiting for " + std::string(what))) {
        throw RuntimeError("link tcp: timed out after " + ms_text(timeout) + " waiting for " +
                           std::string(what) + " from " + peer_);
      }
      continue;
    }
    throw RuntimeError("link tcp: connection to " + peer_ + " lost while waiting for " +
                       std::string(what) + " (" + error_text(errno) + ")");
  }
}

void TcpConnection::close_gracefully(Millis timeout) noexcept {
  if (fd_ < 0) return;
  if (::shutdown(fd_, SHUT_WR) == 0) {
    const auto deadline = Clock::now() + timeout;
    std::array<std::uint8_t, 512> sink;
    try {
      for (;;) {
        const ssize_t n = ::recv(fd_, sink.data(), sink.size(), MSG_DONTWAIT);
        if (n == 0) break;  // the peer closed too: a clean end on both sides
        if (n > 0 || errno == EINTR) continue;
        if (errno != EAGAIN && errno != EWOULDBLOCK) break;
        if (!wait_ready(fd_, POLLIN, deadline, "closing")) break;
      }
    } catch (...) {
      // A failing poll only shortens the wait; the socket is closed below.
    }
  }
  close();
}

// --- TcpServer ---------------------------------------------------------------

TcpServer::TcpServer(std::uint16_t port, const std::string& host) {
  sockaddr_in a = make_address(host, port);
  const std::string wanted = host + ":" + std::to_string(port);
  fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) throw RuntimeError("link tcp: cannot create a socket (" + error_text(errno) + ")");
  // A restarted simulator must get its port back while the previous
  // connection lingers in TIME_WAIT.
  const int one = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 || ::listen(fd_, 1) != 0) {
    const int err = errno;
    close_fd(fd_);
    throw RuntimeError("link tcp: cannot listen on " + wanted + " (" + error_text(err) + ")");
  }
  socklen_t len = sizeof a;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    const int err = errno;
    close_fd(fd_);
    throw RuntimeError("link tcp: cannot read the port of " + wanted + " (" + error_text(err) +
                       ")");
  }
  port_ = ntohs(a.sin_port);
  address_ = address_text(a);
}

TcpServer::TcpServer(TcpServer&& other) noexcept
    : fd_(other.fd_), port_(other.port_), address_(std::move(other.address_)) {
  other.fd_ = -1;
}

TcpServer& TcpServer::operator=(TcpServer&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = other.fd_;
    port_ = other.port_;
    address_ = std::move(other.address_);
    other.fd_ = -1;
  }
  return *this;
}

TcpServer::~TcpServer() {
  close();
}

void TcpServer::close() noexcept {
  close_fd(fd_);
}

TcpConnection TcpServer::accept(Millis timeout) {
  if (fd_ < 0) throw RuntimeError("link tcp: accept on a closed server");
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    if (!wait_ready(fd_, POLLIN, deadline, "accepting on " + address_)) {
      throw RuntimeError("link tcp: no client connected to " + address_ + " within " +
                         ms_text(timeout));
    }
    sockaddr_in peer{};
    socklen_t len = sizeof peer;
    const int fd =
        ::accept4(fd_, reinterpret_cast<sockaddr*>(&peer), &len, SOCK_CLOEXEC | SOCK_NONBLOCK);
    if (fd >= 0) {
      TcpConnection c(fd, address_text(peer));  // owns fd from here, even if the next line throws
      configure_connected(fd);
      return c;
    }
    // A client that gave up between poll and accept is not an error here.
    if (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK || errno == ECONNABORTED) {
      continue;
    }
    throw RuntimeError("link tcp: accept on " + address_ + " failed (" + error_text(errno) + ")");
  }
}

// --- Client ------------------------------------------------------------------

TcpConnection tcp_connect(const std::string& host, std::uint16_t port, Millis timeout) {
  const sockaddr_in a = make_address(host, port);
  const std::string target = host + ":" + std::to_string(port);
  const auto deadline = Clock::now() + timeout;
  int last_error = 0;
  for (;;) {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    if (fd < 0) throw RuntimeError("link tcp: cannot create a socket (" + error_text(errno) + ")");
    TcpConnection c(fd, target);  // closes the attempt's socket on every way out
    int err = 0;
    if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
      err = errno;
      if (err == EINPROGRESS || err == EINTR) {
        if (!wait_ready(fd, POLLOUT, deadline, "connecting to " + target)) {
          err = ETIMEDOUT;
        } else {
          socklen_t len = sizeof err;
          if (::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len) != 0) err = errno;
        }
      }
    }
    if (err == 0) {
      configure_connected(fd);
      return c;
    }
    c.close();
    // An attempt cut short by the deadline says less than the refusal
    // before it.
    if (err != ETIMEDOUT || last_error == 0) last_error = err;
    // Refused or unreachable for now: the server may not listen yet.
    const bool transient = err == ECONNREFUSED || err == ETIMEDOUT || err == ECONNRESET ||
                           err == EAGAIN || err == ENETUNREACH || err == EHOSTUNREACH;
    if (!transient) {
      throw RuntimeError("link tcp: cannot connect to " + target + " (" + error_text(err) + ")");
    }
    const auto left = deadline - Clock::now();
    if (left <= Clock::duration::zero()) break;
    // poll() as a sleep: a signal ends it with EINTR, where sleep_for would
    // sleep on.
    const auto pause = std::chrono::ceil<Millis>(std::min<Clock::duration>(left, Millis(20)));
    if (::poll(nullptr, 0, static_cast<int>(pause.count())) < 0 && errno == EINTR) {
      throw_if_interrupted("connecting to " + target);
    }
  }
  throw RuntimeError("link tcp: could not connect to " + target + " within " + ms_text(timeout) +
                     " (last error: " + error_text(last_error) + ")");
}

Packet receive_packet(TcpConnection& connection, PacketStreamReader& reader, Millis timeout,
                      std::string_view what) {
  const auto deadline = Clock::now() + timeout;
  std::array<std::uint8_t, 4096> buffer;
  for (;;) {
    if (std::optional<Packet> p = reader.next()) return std::move(*p);
    const std::size_t n = connection.receive_until(buffer, deadline, timeout, what);
    reader.feed(std::span(buffer).first(n));
  }
}

}  // namespace rvd::link
