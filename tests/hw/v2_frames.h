// Frames of protocol version 2 (the previous layout: DATA payload of 19 bytes with the previous sample in
// full, parity as 8 nibble bytes after the COBS bytes), built here byte by byte from docs/protocol.md so
// that the tests check the host's and the relays' compatibility against the old layout itself, not
// against the firmware's (version-3) builders. Only the Reed-Solomon remainder comes from tg_fec_parity
// (the same code in both versions).
#pragma once

#include <cstdint>
#include <vector>

#include "firmware/protocol/tg_protocol.h"

namespace tangible::test {

// Decoded version-2 DATA message (37 bytes): sample number, angles, age of the previous sample (ms, 0 =
// none) and the previous angles in full; an empty link section, or the given parent and port.
inline std::vector<uint8_t> v2_data_message(uint32_t creator, uint16_t seq, uint16_t sample, const uint16_t raw[4],
                                            uint8_t prev_age_ms, const uint16_t prev_raw[4], uint32_t parent = 0,
                                            uint8_t port = TG_PORT_EMPTY) {
  std::vector<uint8_t> m;
  auto u16 = [&m](uint16_t v) {
    m.push_back(static_cast<uint8_t>(v));
    m.push_back(static_cast<uint8_t>(v >> 8));
  };
  auto u32 = [&m](uint32_t v) {
    for (int i = 0; i < 4; ++i) m.push_back(static_cast<uint8_t>(v >> (8 * i)));
  };
  m.push_back(static_cast<uint8_t>((2u << 4) | TG_KIND_DATA));
  u32(creator);
  u16(seq);
  u16(sample);
  for (int i = 0; i < 4; ++i) u16(raw[i]);
  m.push_back(prev_age_ms);
  for (int i = 0; i < 4; ++i) u16(prev_age_ms ? prev_raw[i] : 0);
  u32(tg_crc32c(m.data(), m.size()));
  u32(parent);
  m.push_back(port);
  u16(tg_crc16(m.data() + 26, 9));
  return m;
}

// The wire bytes of a version-2 message frame: COBS, 4 parity symbols as 8 nibble bytes 0xA0 | nibble
// (high nibble first), the delimiter.
inline std::vector<uint8_t> v2_wire(const std::vector<uint8_t>& m) {
  std::vector<uint8_t> w(TG_COBS_MAX_ENCODED(m.size()) + 1);
  w.resize(tg_cobs_encode(m.data(), m.size(), w.data()) - 1);
  uint8_t p[TG_FEC_SYMBOLS];
  tg_fec_parity(w.data(), w.size(), p);
  for (uint8_t s : p) {
    w.push_back(static_cast<uint8_t>(0xA0u | (s >> 4)));
    w.push_back(static_cast<uint8_t>(0xA0u | (s & 0x0Fu)));
  }
  w.push_back(0);
  return w;
}

}  // namespace tangible::test
