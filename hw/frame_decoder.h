// FrameDecoder: bytes from the link in, validated messages out, with per-part counters. The framing and
// validation are the firmware's own (tg_framer, tg_check), so host and relays accept exactly the same frames.
#pragma once

#include <cstddef>
#include <array>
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
  uint8_t version = 0;  // protocol version of its newest message (TG_PROTOCOL_VERSION, _V2 or _V1)
  // DATA samples (version 3 and 2 parts: by sample number; version 1: every DATA message is a sample and a lost
  // one cannot be told from another kind). Counted only across a continuous stretch of the part's
  // samples: not across a restart or a silence of more than 2 s.
  uint64_t samples = 0;            // samples whose own DATA message arrived
  uint64_t samples_recovered = 0;  // samples whose own message was lost, recovered from the next one
  uint64_t samples_lost = 0;       // samples that never reached the host (gaps in the sample numbers)
  uint64_t data_gaps = 0;          // intervals longer than kDataGapSeconds between successive samples
  double longest_data_gap = 0.0;   // seconds: longest interval between the times of successive samples
                                   // (received or recovered) of the part; UI stalls do not count here
  bool has_sample = false;
  uint16_t last_sample = 0;
  double last_sample_time = -1.0;  // host seconds of the newest sample (recovered: its own time)
  uint64_t samples_sent() const { return samples + samples_recovered + samples_lost; }
};

// A silence of a part between two samples longer than this is a device gap (the live view's warning).
constexpr double kDataGapSeconds = 0.1;

struct DecoderTotals {
  uint64_t bytes = 0;
  uint64_t frames = 0;      // delimited non-empty frames
  uint64_t accepted = 0;    // messages (DATA/TYPE/CHILD) that passed every check (repaired ones included)
  uint64_t repaired = 0;    // of them: frames corrected by the parity (versions 3 and 2; fec_repair.h)
  uint64_t version1 = 0;    // of them: version-1 messages (an older part)
  uint64_t split = 0;       // of them: frames found inside two frames run together (a lost delimiter)
  uint64_t recovered = 0;   // samples recovered from the next DATA message (extra messages in the output)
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
  // Decodes `n` bytes received at host time `now` (seconds) and appends the accepted messages to `out`;
  // a sample recovered from a DATA message comes just before that message (Message::recovered).
  void feed(const uint8_t* bytes, size_t n, double now, std::vector<Message>& out);

  const std::unordered_map<uint32_t, PartCounters>& parts() const { return parts_; }
  const DecoderTotals& totals() const { return totals_; }
  void reset();  // forget everything (a new connection)

 private:
  void on_wire(double now, std::vector<Message>& out);
  // Decodes the n wire bytes of one frame (or of frames run together: depth counts the splits so far);
  // counts a rejected frame only when `count`. Returns whether a frame was accepted.
  bool on_wire_bytes(const uint8_t* w, size_t n, double now, std::vector<Message>& out, int depth, bool count);
  void on_frame(const uint8_t* m, int n, bool repaired, double now, std::vector<Message>& out);
  void count_sample(PartCounters& c, const Message& msg, bool continuous, std::vector<Message>& out);

  // The encoded bytes of the frame being received (the decoder frames itself: a damaged frame is kept
  // whole for the repair, and two frames run together by a lost delimiter are split again).
  std::array<uint8_t, 2 * TG_FRAME_MAX> wire_{};
  size_t wire_n_ = 0;
  bool wire_overflow_ = false;
  std::unordered_map<uint32_t, PartCounters> parts_;
  DecoderTotals totals_;
};

// Parses the fields of a frame that passed tg_check into a Message (no validation here).
Message parse_message(const uint8_t* m, size_t n, double now);

}  // namespace tangible::hw
