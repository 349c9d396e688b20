#pragma once
// A byte link to a device: a serial port (USB CDC or UART, termios raw mode), a TCP connection, or
// one end of a local pair (a pseudo-terminal or a socket pair: the simulated hardware's side is the
// other end). The control loop reads what has arrived and writes its commands without blocking;
// opening is a setup call that throws, reading and writing return a status.

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <utility>

namespace mvp {

class ByteLink {
 public:
  virtual ~ByteLink() = default;
  /// Reads what has arrived, up to `cap` bytes, without waiting: the count (0: nothing yet), or −1
  /// when the link is closed or failed (a pulled cable, a reset board on USB). noexcept.
  virtual long read_some(char* data, std::size_t cap) noexcept = 0;
  /// Writes all `n` bytes (waits at most a short, bounded time for room); false when the link is
  /// down or the bytes could not all go. noexcept.
  virtual bool write_all(const char* data, std::size_t n) noexcept = 0;
  virtual bool is_open() const noexcept = 0;
  /// Tries to open the link again (a serial device that reappeared, a TCP peer that came back);
  /// false when it cannot yet. noexcept; not called every cycle (the caller paces retries).
  virtual bool reopen() noexcept = 0;
  virtual void close() noexcept = 0;
  /// What the link is, for messages ("serial /dev/ttyACM0 @115200").
  virtual const std::string& describe() const noexcept = 0;
};

/// A link over a file descriptor, with an opener that reopen() calls. Non-blocking.
class FdLink final : public ByteLink {
 public:
  /// `opener` returns a new descriptor, or −1 (errno set). It is called once here (throws
  /// IoError with `what` and the system's reason when it fails) and by reopen().
  FdLink(std::function<int()> opener, std::string what);
  /// Wraps an open descriptor (no reopen).
  FdLink(int fd, std::string what);
  ~FdLink() override;
  FdLink(const FdLink&) = delete;
  FdLink& operator=(const FdLink&) = delete;

  long read_some(char* data, std::size_t cap) noexcept override;
  bool write_all(const char* data, std::size_t n) noexcept override;
  bool is_open() const noexcept override { return fd_ >= 0; }
  bool reopen() noexcept override;
  void close() noexcept override;
  const std::string& describe() const noexcept override { return what_; }
  int fd() const noexcept { return fd_; }

 private:
  std::function<int()> opener_;
  std::string what_;
  int fd_ = -1;
  bool socket_ = false;  ///< send() (no SIGPIPE) rather than write()
};

/// A serial device in raw mode (8N1, no flow control, no echo) at `baud` (9600 … 921600).
/// Throws IoError naming the device and the reason.
std::unique_ptr<FdLink> open_serial(const std::string& device, int baud);
/// A TCP connection to host:port (numeric or resolvable host). Throws IoError.
std::unique_ptr<FdLink> open_tcp(const std::string& host, int port);
/// A connected pair of local stream sockets: (host side, device side).
std::pair<std::unique_ptr<FdLink>, std::unique_ptr<FdLink>> socket_link_pair();
/// A pseudo-terminal pair: (host side: the terminal, opened raw as a serial port would be; device
/// side: the master). Bytes cross the kernel's tty layer as they would from a USB CDC device.
std::pair<std::unique_ptr<FdLink>, std::unique_ptr<FdLink>> pty_link_pair();

}  // namespace mvp
