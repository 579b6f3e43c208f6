#include "hw/posix_serial_port.h"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "hw/custom_baud.h"

namespace tangible::hw {

namespace {
bool is_pseudo_terminal(int fd) {
  char name[64];
  return ttyname_r(fd, name, sizeof name) == 0 && std::strncmp(name, "/dev/pts/", 9) == 0;
}

speed_t speed_of(int baud) {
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
    default:
      return B0;  // no constant: set through termios2 (custom_baud.h)
  }
}
}  // namespace

bool set_raw_mode(int fd, int baud) {
  termios t{};
  if (tcgetattr(fd, &t) != 0) return false;
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~(CSTOPB | CRTSCTS);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  const speed_t speed = speed_of(baud);
  cfsetispeed(&t, speed == B0 ? B230400 : speed);
  cfsetospeed(&t, speed == B0 ? B230400 : speed);
  if (tcsetattr(fd, TCSANOW, &t) != 0) return false;
  // E.g. 250000 baud (the DIY kit's link): through termios2. Linux keeps it on a pseudo-terminal too
  // (Pty::client_baud reads it back); elsewhere a pty may refuse it, which is no failure there.
  return speed != B0 || set_custom_baud(fd, baud) || !isatty(fd) || is_pseudo_terminal(fd);
}

Result<std::unique_ptr<SerialPort>> PosixSerialPort::open(const std::string& path, int baud) {
  const int fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return Error{path + ": cannot open: " + std::strerror(errno)};
  if (!isatty(fd)) {
    ::close(fd);
    return Error{path + ": not a terminal device"};
  }
  if (!set_raw_mode(fd, baud)) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    return Error{path + ": cannot set raw mode: " + why};
  }
  tcflush(fd, TCIOFLUSH);
  return std::unique_ptr<SerialPort>(new PosixSerialPort(fd, path));
}

PosixSerialPort::~PosixSerialPort() {
  if (fd_ >= 0) ::close(fd_);
}

Result<size_t> PosixSerialPort::read(uint8_t* buf, size_t cap, int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms < 0 ? 0 : timeout_ms);
  if (r < 0) {
    if (errno == EINTR) return size_t{0};
    return Error{path_ + ": poll: " + std::strerror(errno)};
  }
  if (r == 0) return size_t{0};
  if (!(p.revents & POLLIN)) return Error{path_ + ": port closed"};  // POLLHUP / POLLERR / POLLNVAL only
  const ssize_t n = ::read(fd_, buf, cap);
  if (n > 0) return static_cast<size_t>(n);
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return size_t{0};
  return Error{path_ + ": " + (n == 0 ? std::string("port closed") : std::string(std::strerror(errno)))};
}

Status PosixSerialPort::write(const uint8_t* bytes, size_t n) {
  size_t done = 0;
  int waits = 0;
  while (done < n) {
    const ssize_t w = ::write(fd_, bytes + done, n - done);
    if (w > 0) {
      done += static_cast<size_t>(w);
      continue;
    }
    if (w < 0 && errno != EAGAIN && errno != EINTR) return Error{path_ + ": write: " + std::strerror(errno)};
    pollfd p{fd_, POLLOUT, 0};
    if (::poll(&p, 1, 10) < 0 && errno != EINTR) return Error{path_ + ": poll: " + std::strerror(errno)};
    if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) return Error{path_ + ": port closed"};
    if (++waits > 10) return Error{path_ + ": write timed out"};
  }
  return {};
}

}  // namespace tangible::hw
