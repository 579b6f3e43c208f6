// SerialReader: the host's reader thread. Opens the port (and re-opens it when it vanishes), polls the
// device every 10 ms (kPollPeriodSeconds), decodes, tracks the topology and publishes the newest DeviceState for the UI thread
// (StatePublisher: the reader never waits on the renderer). Topology events are queued for the UI.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "hw/host_link.h"
#include "hw/serial_port.h"
#include "hw/state_publisher.h"

namespace tangible::hw {

using PortOpener = std::function<Result<std::unique_ptr<SerialPort>>()>;

struct ReaderOptions {
  double poll_period = kPollPeriodSeconds;  // seconds between polls
  double reconnect_period = 0.25;  // seconds between attempts to (re)open the port
};

struct ReaderStatus {
  bool connected = false;
  int connects = 0;        // successful opens
  int disconnects = 0;     // ports that vanished
  std::string last_error;  // of the newest failed open or read
};

class SerialReader {
 public:
  // `open` is called to (re)connect, e.g. [path] { return open_serial_port(path); }.
  explicit SerialReader(PortOpener open, ReaderOptions options = {});
  ~SerialReader();  // stops the thread
  SerialReader(const SerialReader&) = delete;
  SerialReader& operator=(const SerialReader&) = delete;

  void start();
  void stop();
  // Newest published state (cheap; never blocks on the reader for longer than a pointer copy).
  std::shared_ptr<const DeviceState> latest() const { return publisher_.latest(); }
  std::vector<TopologyEvent> take_events();
  ReaderStatus status() const;
  // Seconds on the reader's clock (the time base of DeviceState::time and last_heard).
  double clock() const;

 private:
  void run();
  void publish(const HostLink& link, bool connected, const std::string& name);

  PortOpener open_;
  ReaderOptions options_;
  StatePublisher publisher_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  mutable std::mutex mutex_;  // events_ and status_
  std::vector<TopologyEvent> events_;
  ReaderStatus status_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

}  // namespace tangible::hw
