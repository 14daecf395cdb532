// A small POSIX serial port (termios): raw mode, 8N1, no flow control, a fixed baud rate (921600 for
// the SVH's RS-485 dongle). Works on a pseudo-terminal too, where the baud rate is accepted and ignored.
//
// Errors: open() throws DriverError naming the path and the OS's errno text. The I/O calls used on the
// driver's real-time thread (read_some, write_all) are noexcept and report through their return value;
// last_error() then names the failed call, the path and the errno text (built on demand, not on the I/O
// path). A hang-up (USB unplugged, the pty's other side closed) reads as an error (kHangUp).
//
// Threading: one thread at a time (the driver's I/O thread, or start() before it runs).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace telegrasp {

class SerialPort {
 public:
  SerialPort() = default;
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  /// Opens path (closing any port already open): O_RDWR | O_NOCTTY | O_NONBLOCK, an exclusive
  /// advisory lock, raw mode, 8N1, no flow control, CLOCAL | CREAD, baud_hz (one of the standard
  /// rates 9600 … 921600). Throws DriverError "<path>: <what>: <errno text>".
  void open(const std::string& path, int baud_hz = 921600);
  bool is_open() const noexcept { return fd_ >= 0; }
  const std::string& path() const noexcept { return path_; }
  int fd() const noexcept { return fd_; }

  static constexpr long kHangUp = -1;  ///< read_some: the line hung up or failed (see last_error())
  /// Reads up to n bytes, waiting at most timeout_s for the first to arrive. Returns the number read
  /// (0 on timeout or EINTR) or kHangUp.
  long read_some(std::uint8_t* buf, std::size_t n, double timeout_s) noexcept;
  /// Writes all n bytes, waiting at most timeout_s for the line to drain when its buffer is full.
  /// False on an error, a hang-up or the timeout.
  bool write_all(const std::uint8_t* data, std::size_t n, double timeout_s) noexcept;
  /// Discards bytes received but not read yet.
  void flush_input() noexcept;
  void close() noexcept;

  /// "<path>: <call>: <errno text>" for the last failed call ("" when none failed).
  std::string last_error() const;
  int last_errno() const noexcept { return errno_; }

 private:
  void fail(const char* call, int err) noexcept { last_call_ = call, errno_ = err; }

  int fd_ = -1;
  std::string path_;
  const char* last_call_ = nullptr;  // a string literal
  int errno_ = 0;
};

}  // namespace telegrasp
