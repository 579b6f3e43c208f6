// PosixSerialPort: SerialPort on a POSIX tty or pseudo-terminal via termios (raw 8N1, non-blocking fd
// plus poll(2) for timeouts).
#pragma once

#include "hw/serial_port.h"

namespace tangible::hw {

class PosixSerialPort final : public SerialPort {
 public:
  static Result<std::unique_ptr<SerialPort>> open(const std::string& path, int baud);
  ~PosixSerialPort() override;
  Result<size_t> read(uint8_t* buf, size_t cap, int timeout_ms) override;
  Status write(const uint8_t* bytes, size_t n) override;
  std::string name() const override { return path_; }

 private:
  PosixSerialPort(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
  int fd_ = -1;
  std::string path_;
};

// Puts a tty fd in raw 8N1 mode at `baud` (ignored by pseudo-terminals): the standard termios speeds, or
// any other one (250000 for the DIY kit) through termios2 on Linux. Returns false on failure.
bool set_raw_mode(int fd, int baud);

}  // namespace tangible::hw
