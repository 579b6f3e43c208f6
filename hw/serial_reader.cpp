#include "hw/serial_reader.h"

namespace tangible::hw {

SerialReader::SerialReader(PortOpener open, ReaderOptions options)
    : open_(std::move(open)), options_(options) {}

SerialReader::~SerialReader() { stop(); }

void SerialReader::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] { run(); });
}

void SerialReader::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

double SerialReader::clock() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

std::vector<TopologyEvent> SerialReader::take_events() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<TopologyEvent> out;
  out.swap(events_);
  return out;
}

ReaderStatus SerialReader::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

void SerialReader::publish(const HostLink& link, bool connected, const std::string& name) {
  auto s = std::make_shared<DeviceState>(link.snapshot(clock()));
  s->connected = connected;
  s->port = name;
  publisher_.publish(std::move(s));
}

void SerialReader::run() {
  HostLink link;
  const std::vector<uint8_t> poll = HostLink::poll_frame();
  std::unique_ptr<SerialPort> port;
  std::string last_name;
  double next_open = 0, next_poll = 0;
  uint8_t buf[4096];
  while (running_) {
    const double now = clock();
    if (!port) {
      if (now < next_open) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        link.tick(clock());  // parts still time out while the port is gone
        if (auto ev = link.take_events(); !ev.empty()) {
          std::lock_guard<std::mutex> lock(mutex_);
          events_.insert(events_.end(), ev.begin(), ev.end());
        }
        publish(link, false, last_name);
        continue;
      }
      next_open = now + options_.reconnect_period;
      auto opened = open_();
      std::lock_guard<std::mutex> lock(mutex_);
      if (!opened) {
        status_.last_error = opened.error();
        continue;
      }
      port = std::move(opened).value();
      last_name = port->name();
      status_.connected = true;
      status_.connects++;
      continue;
    }
    std::string failure;
    if (now >= next_poll) {
      next_poll = std::max(next_poll + options_.poll_period, now);
      if (auto w = port->write(poll.data(), poll.size()); !w) failure = w.error();
    }
    if (failure.empty()) {
      const int wait_ms = std::max(0, static_cast<int>((next_poll - clock()) * 1000.0));
      auto r = port->read(buf, sizeof buf, wait_ms);
      if (!r) {
        failure = r.error();
      } else if (*r > 0) {
        link.feed(buf, *r, clock());
      }
    }
    link.tick(clock());
    if (auto ev = link.take_events(); !ev.empty()) {
      std::lock_guard<std::mutex> lock(mutex_);
      events_.insert(events_.end(), ev.begin(), ev.end());
    }
    if (!failure.empty()) {
      const std::string name = port->name();
      port.reset();
      {
        std::lock_guard<std::mutex> lock(mutex_);
        status_.connected = false;
        status_.disconnects++;
        status_.last_error = failure;
      }
      publish(link, false, name);
      next_open = clock() + options_.reconnect_period;
      continue;
    }
    publish(link, true, port->name());
  }
}

}  // namespace tangible::hw
