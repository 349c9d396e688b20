#include "mvp/runtime/byte_link.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "mvp/core/error.hpp"

namespace mvp {
namespace {

/// How long write_all waits for room in a full kernel buffer, ms: a link that cannot take one
/// cycle's commands in this time is down as far as the loop is concerned.
constexpr int kWriteWaitMs = 5;

bool set_nonblocking(int fd) noexcept {
  const int flags = ::fcntl(fd, F_GETFL, 0);
  return flags >= 0 && ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) == 0;
}

speed_t baud_constant(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: break;
  }
  throw InputError("baud", std::to_string(baud),
                   "expected one of 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600");
}

/// Raw mode: no line discipline, no echo, 8N1, no flow control; reads return what is there.
bool make_raw(int fd, speed_t speed) noexcept {
  termios t{};
  if (::tcgetattr(fd, &t) != 0) return false;
  ::cfmakeraw(&t);
  t.c_cflag |= (CLOCAL | CREAD);
  t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | CRTSCTS | PARENB);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (speed != 0 && (::cfsetispeed(&t, speed) != 0 || ::cfsetospeed(&t, speed) != 0)) return false;
  return ::tcsetattr(fd, TCSANOW, &t) == 0;
}

std::string reason() { return std::strerror(errno); }

bool is_socket(int fd) noexcept {
  struct stat st {};
  return ::fstat(fd, &st) == 0 && S_ISSOCK(st.st_mode);
}

}  // namespace

FdLink::FdLink(std::function<int()> opener, std::string what)
    : opener_(std::move(opener)), what_(std::move(what)) {
  fd_ = opener_();
  if (fd_ < 0) throw IoError(what_, reason(), "a device or peer that can be opened");
  socket_ = is_socket(fd_);
}

FdLink::FdLink(int fd, std::string what) : what_(std::move(what)), fd_(fd) {
  if (fd_ < 0 || !set_nonblocking(fd_)) throw IoError(what_, reason(), "an open descriptor");
  socket_ = is_socket(fd_);
}

FdLink::~FdLink() { close(); }

void FdLink::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

bool FdLink::reopen() noexcept {
  close();
  if (!opener_) return false;
  try {
    fd_ = opener_();
  } catch (...) {
    fd_ = -1;
  }
  socket_ = fd_ >= 0 && is_socket(fd_);
  return fd_ >= 0;
}

long FdLink::read_some(char* data, std::size_t cap) noexcept {
  if (fd_ < 0) return -1;
  const ssize_t n = ::read(fd_, data, cap);
  if (n > 0) return static_cast<long>(n);
  if (n == 0) {
    // A stream socket's peer closed; a tty with VMIN 0 just has nothing (isatty tells them apart).
    if (::isatty(fd_)) return 0;
    close();
    return -1;
  }
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return 0;
  close();  // EIO: the device went away (USB unplugged), ECONNRESET...
  return -1;
}

bool FdLink::write_all(const char* data, std::size_t n) noexcept {
  std::size_t done = 0;
  int waits = 0;
  while (done < n) {
    if (fd_ < 0) return false;
    // send() on a socket (no SIGPIPE when the peer is gone), write() on a tty.
    const ssize_t w = socket_ ? ::send(fd_, data + done, n - done, MSG_NOSIGNAL | MSG_DONTWAIT)
                              : ::write(fd_, data + done, n - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      close();
      return false;
    }
    if (waits++ > 0) return false;  // one bounded wait for room, then give up this write
    pollfd p{fd_, POLLOUT, 0};
    ::poll(&p, 1, kWriteWaitMs);
  }
  return true;
}

std::unique_ptr<FdLink> open_serial(const std::string& device, int baud) {
  const speed_t speed = baud_constant(baud);
  auto opener = [device, speed]() -> int {
    const int fd = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return -1;
    if (!make_raw(fd, speed)) {
      const int e = errno;
      ::close(fd);
      errno = e;
      return -1;
    }
    ::tcflush(fd, TCIOFLUSH);
    return fd;
  };
  return std::make_unique<FdLink>(opener, "serial " + device + " @" + std::to_string(baud));
}

std::unique_ptr<FdLink> open_tcp(const std::string& host, int port) {
  if (port <= 0 || port > 65535) throw InputError("port", std::to_string(port), "expected 1 … 65535");
  auto opener = [host, port]() -> int {
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    addrinfo* res = nullptr;
    if (::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res) != 0 || !res) {
      errno = EHOSTUNREACH;
      return -1;
    }
    int fd = -1;
    for (addrinfo* a = res; a; a = a->ai_next) {
      fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
      if (fd < 0) continue;
      if (::connect(fd, a->ai_addr, a->ai_addrlen) == 0) break;
      ::close(fd);
      fd = -1;
    }
    ::freeaddrinfo(res);
    if (fd < 0) return -1;
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));  // a line goes when written
    set_nonblocking(fd);
    return fd;
  };
  return std::make_unique<FdLink>(opener, "tcp " + host + ":" + std::to_string(port));
}

std::pair<std::unique_ptr<FdLink>, std::unique_ptr<FdLink>> socket_link_pair() {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0)
    throw IoError("socketpair", reason(), "a local socket pair");
  return {std::make_unique<FdLink>(fds[0], "socket pair (host side)"),
          std::make_unique<FdLink>(fds[1], "socket pair (device side)")};
}

std::pair<std::unique_ptr<FdLink>, std::unique_ptr<FdLink>> pty_link_pair() {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0) {
    if (master >= 0) ::close(master);
    throw IoError("posix_openpt", reason(), "a pseudo-terminal");
  }
  char name[128];
  if (::ptsname_r(master, name, sizeof(name)) != 0) {
    ::close(master);
    throw IoError("ptsname", reason(), "a pseudo-terminal's name");
  }
  const int slave = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (slave < 0 || !make_raw(slave, B115200) || !make_raw(master, 0)) {
    ::close(master);
    if (slave >= 0) ::close(slave);
    throw IoError(name, reason(), "a pseudo-terminal in raw mode");
  }
  return {std::make_unique<FdLink>(slave, std::string("pty ") + name + " (host side)"),
          std::make_unique<FdLink>(master, "pty master (device side)")};
}

}  // namespace mvp
