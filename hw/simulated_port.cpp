#include "hw/simulated_port.h"

#include <algorithm>
#include <cstring>
#include <thread>

namespace tangible::hw {

SimulatedPort::SimulatedPort(std::shared_ptr<DeviceSimulator> sim)
    : sim_(std::move(sim)),
      t0_(std::chrono::steady_clock::now() - std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                 std::chrono::duration<double>(sim_->now()))) {}

void SimulatedPort::advance() {
  sim_->advance_to(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count());
  const std::vector<uint8_t> out = sim_->host_read();
  pending_.insert(pending_.end(), out.begin(), out.end());
}

Result<size_t> SimulatedPort::read(uint8_t* buf, size_t cap, int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      advance();
      if (!pending_.empty()) {
        const size_t n = std::min(cap, pending_.size());
        std::memcpy(buf, pending_.data(), n);
        pending_.erase(pending_.begin(), pending_.begin() + static_cast<long>(n));
        return n;
      }
    }
    if (std::chrono::steady_clock::now() >= deadline) return size_t{0};
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

Status SimulatedPort::write(const uint8_t* bytes, size_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  advance();
  sim_->host_write(bytes, n);
  return {};
}

}  // namespace tangible::hw
