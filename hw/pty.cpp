#include "hw/pty.h"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "hw/custom_baud.h"
#include "hw/posix_serial_port.h"

namespace tangible::hw {

Result<Pty> Pty::open() {
  Pty p;
  char name[256] = {0};
  if (openpty(&p.master_, &p.slave_, name, nullptr, nullptr) != 0)
    return Error{std::string("openpty: ") + std::strerror(errno)};
  p.slave_path_ = name;
  if (!set_raw_mode(p.slave_, kDeviceBaud)) return Error{p.slave_path_ + ": cannot set raw mode"};
  fcntl(p.master_, F_SETFL, fcntl(p.master_, F_GETFL) | O_NONBLOCK);
  fcntl(p.master_, F_SETFD, FD_CLOEXEC);
  fcntl(p.slave_, F_SETFD, FD_CLOEXEC);
  return p;
}

int Pty::client_baud() const { return tty_baud(master_); }

Pty::Pty(Pty&& o) noexcept { *this = std::move(o); }

Pty& Pty::operator=(Pty&& o) noexcept {
  if (this != &o) {
    close();
    master_ = o.master_;
    slave_ = o.slave_;
    slave_path_ = std::move(o.slave_path_);
    o.master_ = o.slave_ = -1;
  }
  return *this;
}

Pty::~Pty() { close(); }

void Pty::close() {
  if (master_ >= 0) ::close(master_);
  if (slave_ >= 0) ::close(slave_);
  master_ = slave_ = -1;
}

Result<size_t> Pty::read(uint8_t* buf, size_t cap, int timeout_ms) {
  pollfd p{master_, POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r <= 0) return size_t{0};
  const ssize_t n = ::read(master_, buf, cap);
  if (n > 0) return static_cast<size_t>(n);
  if (n < 0 && (errno == EAGAIN || errno == EINTR || errno == EIO)) return size_t{0};  // EIO: no client
  return Error{slave_path_ + ": master read: " + std::strerror(errno)};
}

Status Pty::write(const uint8_t* bytes, size_t n) {
  size_t done = 0;
  int waits = 0;
  while (done < n) {
    const ssize_t w = ::write(master_, bytes + done, n - done);
    if (w > 0) {
      done += static_cast<size_t>(w);
      continue;
    }
    if (w < 0 && errno != EAGAIN && errno != EINTR)
      return Error{slave_path_ + ": master write: " + std::strerror(errno)};
    pollfd p{master_, POLLOUT, 0};
    ::poll(&p, 1, 10);
    if (++waits > 100) return Error{slave_path_ + ": client is not reading"};
  }
  return {};
}

}  // namespace tangible::hw
