// Message: one validated protocol message as the host sees it (the layout is
// firmware/protocol/tg_protocol.h).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/protocol/tg_protocol.h"

namespace tangible::hw {

enum class MessageKind : uint8_t { kData = TG_KIND_DATA, kType = TG_KIND_TYPE, kChild = TG_KIND_CHILD };

struct TypeInfo {
  uint8_t part_kind = 0;              // TG_PART_JOINT or TG_PART_SPLITTER
  uint8_t subtype = TG_SUBTYPE_NONE;  // splitter type index in the kit
  std::array<uint8_t, 3> colour{};    // sRGB
  uint8_t fw_major = 0, fw_minor = 0;
  uint8_t outlets = 0;
  bool operator==(const TypeInfo&) const = default;
};

struct Message {
  MessageKind kind = MessageKind::kData;
  uint8_t version = TG_PROTOCOL_VERSION;  // protocol version of the frame (_V2, _V1: an older part)
  uint32_t creator = 0;
  uint16_t seq = 0;  // a recovered sample has its carrier's sequence number (its own is not on the wire)
  uint32_t parent = 0;                      // 0: the creator is plugged into the host
  uint8_t port = TG_PORT_EMPTY;             // outlet of the parent
  std::array<uint16_t, 4> raw_angles{};     // kData: twist1, bend a, bend b, twist2; 14-bit steps
  // kData of version 3 or 2: the part's sample number (DATA only, 0 at boot), and the previous sample it
  // carries again (prev_age_ms: ms between the two sensor reads, 0 = none).
  uint16_t sample = 0;
  uint8_t prev_age_ms = 0;
  std::array<uint16_t, 4> prev_raw{};
  // A sample whose own DATA message was lost, recovered from the next one (its carrier): raw_angles and
  // sample are the recovered sample's, time is the carrier's time minus the age (its own time on the
  // host clock, as if it had arrived with the carrier's latency), bytes are the carrier's.
  bool recovered = false;
  TypeInfo type;                            // kType
  uint8_t outlet = 0;                       // kChild
  std::array<int16_t, 4> outlet_q14{};      // kChild: w, x, y, z in Q14
  double time = 0.0;                        // host clock when the frame's last byte was decoded, seconds
  std::array<uint8_t, TG_MSG_MAX> bytes{};  // the validated decoded frame
  uint8_t length = 0;
};

// Angle of a raw 14-bit reading in radians, in [-pi, pi).
inline double raw_to_radians(uint16_t raw) {
  const double turn = static_cast<double>(raw % TG_ANGLE_STEPS) / TG_ANGLE_STEPS;
  return (turn >= 0.5 ? turn - 1.0 : turn) * 6.283185307179586;
}

// Nearest raw 14-bit reading of an angle in radians (any value; wraps).
inline uint16_t radians_to_raw(double radians) {
  double turn = radians / 6.283185307179586;
  turn -= static_cast<double>(static_cast<long long>(turn));
  if (turn < 0) turn += 1.0;
  long long r = static_cast<long long>(turn * TG_ANGLE_STEPS + 0.5);
  return static_cast<uint16_t>(r % TG_ANGLE_STEPS);
}

}  // namespace tangible::hw
