#include "hw/libserialport_port.h"

#include <libserialport.h>

#include <climits>
#include <cstdlib>
#include <filesystem>

#include "hw/posix_serial_port.h"

namespace tangible::hw {

namespace {
std::string last_error(const std::string& path, const char* what) {
  char* msg = sp_last_error_message();
  std::string out = path + ": " + what + ": " + (msg ? msg : "unknown error");
  sp_free_error_message(msg);
  return out;
}
}  // namespace

Result<std::unique_ptr<SerialPort>> LibSerialPort::open(const std::string& path, int baud) {
  sp_port* port = nullptr;
  if (sp_get_port_by_name(path.c_str(), &port) != SP_OK) return Error{last_error(path, "no such port")};
  if (sp_open(port, SP_MODE_READ_WRITE) != SP_OK) {
    const std::string e = last_error(path, "cannot open");
    sp_free_port(port);
    return Error{e};
  }
  if (sp_set_baudrate(port, baud) != SP_OK || sp_set_bits(port, 8) != SP_OK ||
      sp_set_parity(port, SP_PARITY_NONE) != SP_OK || sp_set_stopbits(port, 1) != SP_OK ||
      sp_set_flowcontrol(port, SP_FLOWCONTROL_NONE) != SP_OK) {
    const std::string e = last_error(path, "cannot configure");
    sp_close(port);
    sp_free_port(port);
    return Error{e};
  }
  sp_flush(port, SP_BUF_BOTH);
  return std::unique_ptr<SerialPort>(new LibSerialPort(port, path));
}

LibSerialPort::~LibSerialPort() {
  if (port_) {
    sp_close(port_);
    sp_free_port(port_);
  }
}

Result<size_t> LibSerialPort::read(uint8_t* buf, size_t cap, int timeout_ms) {
  // A timeout of 0 means "forever" to libserialport; never block longer than asked.
  const int r =
      sp_blocking_read_next(port_, buf, cap, static_cast<unsigned>(timeout_ms < 1 ? 1 : timeout_ms));
  if (r < 0) return Error{last_error(path_, "read")};
  if (r == 0 && !std::filesystem::exists(path_)) return Error{path_ + ": port vanished"};
  return static_cast<size_t>(r);
}

Status LibSerialPort::write(const uint8_t* bytes, size_t n) {
  const int r = sp_blocking_write(port_, bytes, n, 100);
  if (r < 0) return Error{last_error(path_, "write")};
  if (static_cast<size_t>(r) != n) return Error{path_ + ": write timed out"};
  return {};
}

Result<std::unique_ptr<SerialPort>> open_serial_port(const std::string& path, int baud) {
  if (baud <= 0) return Error{path + ": " + std::to_string(baud) + " baud: expected a positive speed"};
  std::error_code ec;
  const std::string real = std::filesystem::canonical(path, ec).string();
  if (ec) return Error{path + ": " + ec.message()};
  if (real.rfind("/dev/pts/", 0) == 0 || real == "/dev/ptmx") return PosixSerialPort::open(path, baud);
  auto sp = LibSerialPort::open(real, baud);
  if (sp) return sp;
  auto posix = PosixSerialPort::open(path, baud);
  if (posix) return posix;
  return Error{sp.error() + "; " + posix.error()};
}

Result<std::vector<PortInfo>> list_serial_ports() {
  sp_port** ports = nullptr;
  if (sp_list_ports(&ports) != SP_OK) return Error{last_error("serial ports", "cannot list")};
  std::vector<PortInfo> out;
  for (int i = 0; ports[i]; ++i) {
    PortInfo info;
    info.path = sp_get_port_name(ports[i]);
    if (const char* d = sp_get_port_description(ports[i])) info.description = d;
    out.push_back(std::move(info));
  }
  sp_free_port_list(ports);
  return out;
}

}  // namespace tangible::hw
