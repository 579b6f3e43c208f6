// FrameDecoder: bytes from the link in, validated messages out, with per-part counters. The framing and
// validation are the firmware's own (tg_framer, tg_check), so host and relays accept exactly the same frames.
#pragma once

#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "firmware/protocol/tg_protocol.h"
#include "hw/message.h"

namespace tangible::hw {

struct PartCounters {
  uint64_t received = 0;  // accepted messages of this creator
  uint64_t data = 0, type = 0, child = 0;
  uint64_t crc_errors = 0;  // rejected frames whose (untrustworthy) creator field names this part
  uint64_t lost = 0;        // messages missing by sequence gap (includes DATA superseded in relay queues)
  uint64_t restarts = 0;    // sequence went backwards (reboot: power loss, re-plug); after a silence of
                            // more than 2 s the sequence is re-synchronised without counting losses
  uint64_t duplicates = 0;
  double last_seen = -1.0;  // host time of the newest accepted message, seconds; -1 never
  uint16_t last_seq = 0;
};

struct DecoderTotals {
  uint64_t bytes = 0;
  uint64_t frames = 0;      // delimited non-empty frames
  uint64_t accepted = 0;    // messages (DATA/TYPE/CHILD) that passed every check
  uint64_t end_frames = 0;  // valid END frames (answers closed)
  uint64_t cobs_errors = 0, oversize = 0, version_errors = 0, kind_errors = 0, length_errors = 0;
  uint64_t crc_errors = 0;       // end-to-end CRC-32C (or POLL/END CRC-16)
  uint64_t link_crc_errors = 0;  // link-section CRC-16
  uint64_t rejected() const {
    return cobs_errors + oversize + version_errors + kind_errors + length_errors + crc_errors +
           link_crc_errors;
  }
};

class FrameDecoder {
 public:
  // Decodes `n` bytes received at host time `now` (seconds) and appends the accepted messages to `out`.
  void feed(const uint8_t* bytes, size_t n, double now, std::vector<Message>& out);

  const std::unordered_map<uint32_t, PartCounters>& parts() const { return parts_; }
  const DecoderTotals& totals() const { return totals_; }
  void reset();  // forget everything (a new connection)

 private:
  void on_frame(const uint8_t* m, int n, double now, std::vector<Message>& out);

  tg_framer framer_{};
  std::unordered_map<uint32_t, PartCounters> parts_;
  DecoderTotals totals_;
};

// Parses the fields of a frame that passed tg_check into a Message (no validation here).
Message parse_message(const uint8_t* m, size_t n, double now);

}  // namespace tangible::hw
