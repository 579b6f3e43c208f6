// SimulatedPort: the device simulator in-process, behind the SerialPort interface (no pty): writes go to
// the base part, reads return what it answered. The simulator advances on the wall clock.
#pragma once

#include <chrono>
#include <memory>
#include <mutex>

#include "hw/device_simulator.h"
#include "hw/serial_port.h"

namespace tangible::hw {

class SimulatedPort final : public SerialPort {
 public:
  explicit SimulatedPort(std::shared_ptr<DeviceSimulator> sim);
  Result<size_t> read(uint8_t* buf, size_t cap, int timeout_ms) override;
  Status write(const uint8_t* bytes, size_t n) override;
  std::string name() const override { return "simulated"; }

 private:
  void advance();
  std::shared_ptr<DeviceSimulator> sim_;
  std::chrono::steady_clock::time_point t0_;
  std::vector<uint8_t> pending_;
  std::mutex mutex_;
};

}  // namespace tangible::hw
