// StatePublisher: hands the newest DeviceState from the reader thread to the UI thread. The writer
// builds a fresh immutable state and swaps a pointer under a lock held for a pointer copy only; the
// reader keeps its shared_ptr as long as it wants. No tearing (a state is never modified after
// publication) and the reader thread never waits on the renderer.
#pragma once

#include <memory>
#include <mutex>

#include "hw/device_state.h"

namespace tangible::hw {

class StatePublisher {
 public:
  void publish(std::shared_ptr<const DeviceState> state) {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_.swap(state);
    // the previous state (now in `state`) is released outside the lock, when this returns
  }
  std::shared_ptr<const DeviceState> latest() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
  }

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const DeviceState> latest_ = std::make_shared<DeviceState>();
};

}  // namespace tangible::hw
