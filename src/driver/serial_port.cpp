#include "telegrasp/driver/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

#include "telegrasp/driver/hand_driver.hpp"

namespace telegrasp {
namespace {

speed_t baud_constant(int baud_hz) {
  switch (baud_hz) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: return 0;
  }
}

int to_poll_ms(double timeout_s) {
  if (!(timeout_s > 0.0)) return 0;
  return static_cast<int>(std::ceil(std::min(timeout_s, 3600.0) * 1000.0));
}

}  // namespace

SerialPort::~SerialPort() { close(); }

void SerialPort::open(const std::string& path, int baud_hz) {
  close();
  path_ = path;
  errno_ = 0;
  last_call_ = nullptr;
  const speed_t speed = baud_constant(baud_hz);
  if (speed == 0) throw DriverError(path + ": unsupported baud rate " + std::to_string(baud_hz) + " (9600 … 921600 expected)");
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    throw DriverError(path + ": open: " + std::strerror(err));
  }
  auto give_up = [&](const char* what) {
    const int err = errno;
    ::close(fd);
    throw DriverError(path + ": " + what + ": " + std::strerror(err));
  };
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EWOULDBLOCK) {
      ::close(fd);
      throw DriverError(path + ": in use by another process (flock)");
    }
    give_up("flock");
  }
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) give_up("tcgetattr (not a terminal?)");
  ::cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSIZE | PARENB | CSTOPB | CRTSCTS);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;  // reads never block: poll() does the waiting
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0) give_up("cfsetspeed");
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) give_up("tcsetattr");
  ::tcflush(fd, TCIOFLUSH);
  fd_ = fd;
}

long SerialPort::read_some(std::uint8_t* buf, std::size_t n, double timeout_s) noexcept {
  if (fd_ < 0) {
    fail("read", EBADF);
    return kHangUp;
  }
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, to_poll_ms(timeout_s));
  if (r < 0) {
    if (errno == EINTR) return 0;
    fail("poll", errno);
    return kHangUp;
  }
  if (r == 0) return 0;
  if ((p.revents & POLLIN) == 0) {  // POLLHUP / POLLERR / POLLNVAL without data
    fail("poll (hang-up)", (p.revents & POLLNVAL) ? EBADF : EIO);
    return kHangUp;
  }
  const ssize_t got = ::read(fd_, buf, n);
  if (got > 0) return static_cast<long>(got);
  if (got == 0) {  // readable with nothing to read: end of file, the line hung up
    fail("read (hang-up)", EIO);
    return kHangUp;
  }
  if (errno == EAGAIN || errno == EINTR) return 0;
  fail("read", errno);
  return kHangUp;
}

bool SerialPort::write_all(const std::uint8_t* data, std::size_t n, double timeout_s) noexcept {
  if (fd_ < 0) {
    fail("write", EBADF);
    return false;
  }
  using clock = std::chrono::steady_clock;
  const auto deadline = clock::now() + std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(timeout_s));
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd_, data + done, n - done);
    if (w > 0) {
      done += static_cast<std::size_t>(w);
      continue;
    }
    if (w < 0 && errno != EAGAIN && errno != EINTR) {
      fail("write", errno);
      return false;
    }
    const double left_s = std::chrono::duration<double>(deadline - clock::now()).count();
    if (left_s <= 0.0) {
      fail("write (timeout)", ETIMEDOUT);
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    const int r = ::poll(&p, 1, to_poll_ms(left_s));
    if (r < 0 && errno != EINTR) {
      fail("poll", errno);
      return false;
    }
    if (r > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0) {
      fail("write (hang-up)", EIO);
      return false;
    }
  }
  return true;
}

void SerialPort::flush_input() noexcept {
  if (fd_ >= 0) ::tcflush(fd_, TCIFLUSH);
}

void SerialPort::close() noexcept {
  if (fd_ >= 0) ::close(fd_);  // also releases the flock
  fd_ = -1;
}

std::string SerialPort::last_error() const {
  if (last_call_ == nullptr) return {};
  return path_ + ": " + last_call_ + ": " + std::strerror(errno_);
}

}  // namespace telegrasp
