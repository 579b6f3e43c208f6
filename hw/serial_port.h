// SerialPort: a byte link to the device. Two implementations: libserialport (real ports, listing) and
// POSIX termios (pseudo-terminals, which libserialport cannot open, and real ttys). open_serial_port
// picks one for a path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/result.h"

namespace tangible::hw {

// The paper's parts' link speed (core/device/kit.h kPaperLinkBaud). Every port is opened at the speed of the
// kit it serves (Kit::link_baud, e.g. 250000 for the DIY kit): there is no default.
constexpr int kDeviceBaud = 230400;

class SerialPort {
 public:
  virtual ~SerialPort() = default;
  // Reads up to `cap` bytes, waiting at most `timeout_ms` (>= 0) for the first one. Returns the count
  // (0 on timeout), or an error when the port has gone (unplugged device, closed pty).
  virtual Result<size_t> read(uint8_t* buf, size_t cap, int timeout_ms) = 0;
  // Writes all bytes (waits at most ~100 ms for room); error when the port has gone.
  virtual Status write(const uint8_t* bytes, size_t n) = 0;
  virtual std::string name() const = 0;
};

struct PortInfo {
  std::string path;         // e.g. /dev/ttyUSB0
  std::string description;  // from libserialport, may be empty
};

// Opens `path` at `baud` (bits per second, > 0) 8N1 raw: termios for pseudo-terminals (or when libserialport
// refuses), else libserialport. Errors name the path (and the speed when it is refused).
Result<std::unique_ptr<SerialPort>> open_serial_port(const std::string& path, int baud);

// The serial ports libserialport sees (pseudo-terminals are not listed).
Result<std::vector<PortInfo>> list_serial_ports();

}  // namespace tangible::hw
