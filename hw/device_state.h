// DeviceState: what the host knows about the device at one moment, as published to the UI thread
// (immutable once published; see state_publisher.h).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hw/frame_decoder.h"
#include "hw/message.h"

namespace tangible::hw {

// One DATA sample of a part as the host got it (directly or recovered from the next message).
struct SampleRecord {
  double time = -1.0;  // host seconds: arrival, or for a recovered sample its own time (Message::time);
                       // a sample that arrived in the same read as the next one: that one's arrival minus
                       // the age it carries (its own time, as a recovered sample's)
  uint16_t seq = 0;    // sequence number of the message that brought it
  uint16_t sample = 0;  // the part's sample number (versions 3 and 2; 0 for version-1 parts)
  bool recovered = false;
  std::array<double, 4> angles{};  // radians in [-pi, pi), before calibration
};

// How many of a part's newest samples a snapshot keeps: 640 ms at 50 Hz, so that a consumer that steps
// once per display frame still takes every sample across a stall of the window (loading, a reduction),
// and its take's gaps are the device's own silences, not the window's.
constexpr size_t kRecentSamples = 32;

struct PartState {
  uint32_t id = 0;
  bool attached = false;
  bool type_known = false;
  TypeInfo type;
  uint32_t parent = 0;           // 0: plugged into the host
  uint8_t port = TG_PORT_EMPTY;  // outlet of the parent
  int attach_count = 0;          // > 1: re-plugged since the link came up
  double last_heard = -1.0;      // host seconds
  // Newest DATA message (joints): raw 14-bit sensor angles and the same in radians, [-pi, pi), before
  // calibration (core/device/joint_angles.h applies zero offsets and polarity).
  bool has_angles = false;
  std::array<uint16_t, 4> raw_angles{};
  std::array<double, 4> angles{};
  uint16_t data_seq = 0;
  double data_time = -1.0;  // host seconds when that DATA message arrived
  // The part's newest samples, oldest first (at most kRecentSamples; the newest is the one above): a
  // consumer keys every one newer than what it took before, recovered ones at their own time.
  std::vector<SampleRecord> recent_samples;
  // Splitters: outlet rotations (w, x, y, z) from CHILD messages, by outlet; all zero until heard.
  std::vector<std::array<double, 4>> outlet_rotations;
  PartCounters counters;
  double data_rate = 0, type_rate = 0, child_rate = 0;  // messages per second over the last second
};

struct DeviceState {
  uint64_t version = 0;  // increases with every published state
  double time = 0.0;     // host seconds
  bool connected = false;
  std::string port;
  std::vector<PartState> parts;  // attached parts in tree order (parents first), then detached ones
  DecoderTotals totals;

  const PartState* find(uint32_t id) const {
    for (const PartState& p : parts)
      if (p.id == id) return &p;
    return nullptr;
  }
};

}  // namespace tangible::hw
