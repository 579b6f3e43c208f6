// Frames of protocol version 1 (the previous layout: DATA payload of 4 x u16 angles, no sample number, no
// parity after the COBS bytes), built here byte by byte from docs/protocol.md so that the tests check the
// host's and the relays' compatibility against the old layout itself, not against the firmware's builders.
#pragma once

#include <cstdint>
#include <vector>

#include "firmware/protocol/tg_protocol.h"

namespace tangible::test {

// Decoded version-1 DATA message (26 bytes) with an empty link section, or the given parent and port.
inline std::vector<uint8_t> v1_data_message(uint32_t creator, uint16_t seq, const uint16_t raw[4],
                                            uint32_t parent = 0, uint8_t port = TG_PORT_EMPTY) {
  std::vector<uint8_t> m;
  auto u16 = [&m](uint16_t v) {
    m.push_back(static_cast<uint8_t>(v));
    m.push_back(static_cast<uint8_t>(v >> 8));
  };
  auto u32 = [&m](uint32_t v) {
    for (int i = 0; i < 4; ++i) m.push_back(static_cast<uint8_t>(v >> (8 * i)));
  };
  m.push_back(static_cast<uint8_t>((1u << 4) | TG_KIND_DATA));
  u32(creator);
  u16(seq);
  for (int i = 0; i < 4; ++i) u16(raw[i]);
  u32(tg_crc32c(m.data(), m.size()));
  u32(parent);
  m.push_back(port);
  u16(tg_crc16(m.data() + 15, 9));
  return m;
}

// The wire bytes of a version-1 frame: COBS and the delimiter, nothing else.
inline std::vector<uint8_t> v1_wire(const std::vector<uint8_t>& m) {
  std::vector<uint8_t> w(TG_COBS_MAX_ENCODED(m.size()) + 1);
  w.resize(tg_cobs_encode(m.data(), m.size(), w.data()));
  return w;
}

}  // namespace tangible::test
