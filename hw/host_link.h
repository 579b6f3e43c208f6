// HostLink: the host end of the protocol without threads or clocks of its own: it makes the POLL
// frames, decodes what comes back, tracks the topology and builds DeviceState snapshots. The reader
// thread (serial_reader.h) drives it with the wall clock; tests drive it with a simulated clock.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <unordered_map>
#include <vector>

#include "firmware/part/tg_part.h"
#include "hw/device_state.h"
#include "hw/frame_decoder.h"
#include "hw/topology.h"

namespace tangible::hw {

// Part timing from the firmware's single definition (firmware/part/tg_part.h), in seconds.
inline constexpr double kDataPeriodSeconds = TG_DATA_PERIOD_MS / 1000.0;  // a joint's DATA messages
inline constexpr double kPollPeriodSeconds = TG_HOST_POLL_PERIOD_MS / 1000.0;  // the host's polls of the base

class HostLink {
 public:
  // The encoded POLL frame the host sends every kPollPeriodSeconds (asks for up to `budget` messages).
  static std::vector<uint8_t> poll_frame(uint8_t budget = 24);

  // Decodes bytes received at host time `now` (seconds). Returns the messages accepted from them
  // (valid until the next call).
  const std::vector<Message>& feed(const uint8_t* bytes, size_t n, double now);
  // Detach timeouts; call after every poll.
  void tick(double now);
  // Topology events since the last call.
  std::vector<TopologyEvent> take_events();
  DeviceState snapshot(double now) const;
  void reset();

  const FrameDecoder& decoder() const { return decoder_; }
  const TopologyTracker& topology() const { return topology_; }

 private:
  struct Live {
    bool has_angles = false;
    std::array<uint16_t, 4> raw{};
    uint16_t data_seq = 0;
    double data_time = -1.0;
    std::vector<std::array<double, 4>> outlets;
    std::deque<SampleRecord> samples;  // newest kRecentSamples, oldest first
    std::array<std::deque<double>, 3> recent;  // arrival times of data/type/child within the last second
  };

  FrameDecoder decoder_;
  TopologyTracker topology_;
  std::unordered_map<uint32_t, Live> live_;
  std::vector<Message> batch_;
  std::vector<TopologyEvent> events_;
  mutable uint64_t version_ = 0;
};

}  // namespace tangible::hw
