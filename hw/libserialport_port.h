// LibSerialPort: SerialPort on a real serial port through libserialport (USB adapters, on-board UARTs).
// libserialport cannot open pseudo-terminals: use PosixSerialPort for those.
#pragma once

#include "hw/serial_port.h"

struct sp_port;

namespace tangible::hw {

class LibSerialPort final : public SerialPort {
 public:
  static Result<std::unique_ptr<SerialPort>> open(const std::string& path, int baud);
  ~LibSerialPort() override;
  Result<size_t> read(uint8_t* buf, size_t cap, int timeout_ms) override;
  Status write(const uint8_t* bytes, size_t n) override;
  std::string name() const override { return path_; }

 private:
  LibSerialPort(sp_port* port, std::string path) : port_(port), path_(std::move(path)) {}
  sp_port* port_ = nullptr;
  std::string path_;
};

}  // namespace tangible::hw
