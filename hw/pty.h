// Pty: a pseudo-terminal pair for exposing the simulated device as a serial port. The simulator keeps
// the master; clients open slave_path() like any tty (PosixSerialPort). The slave is held open too (raw
// mode) so that clients may come and go without the master seeing a hang-up.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/common/result.h"

namespace tangible::hw {

class Pty {
 public:
  static Result<Pty> open();
  Pty(Pty&& o) noexcept;
  Pty& operator=(Pty&& o) noexcept;
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;
  ~Pty();

  const std::string& slave_path() const { return slave_path_; }
  // Reads what the client wrote, waiting at most timeout_ms; returns the count (0 on timeout).
  Result<size_t> read(uint8_t* buf, size_t cap, int timeout_ms);
  // Writes everything to the client (waits for room).
  Status write(const uint8_t* bytes, size_t n);
  // The speed the client last set on the slave (bits per second; Pty::open sets kDeviceBaud), so that a
  // test sees the baud a host opened the port at; -1 where the system cannot tell (custom_baud.h).
  int client_baud() const;

 private:
  Pty() = default;
  void close();
  int master_ = -1, slave_ = -1;
  std::string slave_path_;
};

}  // namespace tangible::hw
