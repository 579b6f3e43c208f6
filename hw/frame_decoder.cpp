#include "hw/frame_decoder.h"

#include <algorithm>
#include <cstring>
#include <iterator>

#include "hw/fec_repair.h"

namespace tangible::hw {

// A part unheard for this long was detached (topology.h); its sequence is not compared across the gap.
constexpr double kResyncSeconds = 2.0;

Message parse_message(const uint8_t* m, size_t n, double now) {
  Message msg;
  msg.kind = static_cast<MessageKind>(tg_kind_of(m));
  msg.version = tg_version_of(m);
  msg.creator = tg_creator_of(m);
  msg.seq = tg_seq_of(m);
  msg.parent = tg_parent_of(m, n);
  msg.port = tg_port_of(m, n);
  msg.time = now;
  const uint8_t* p = tg_payload_of(m);
  switch (msg.kind) {
    case MessageKind::kData:
      if (msg.version == TG_PROTOCOL_VERSION || msg.version == TG_PROTOCOL_VERSION_V2) {
        tg_data_info d;
        tg_data_of(m, &d);
        msg.sample = d.sample;
        msg.prev_age_ms = d.prev_age_ms;
        for (int i = 0; i < 4; ++i) {
          msg.raw_angles[i] = d.raw[i];
          msg.prev_raw[i] = d.prev_raw[i];
        }
      } else {
        for (int i = 0; i < 4; ++i) msg.raw_angles[i] = tg_get_u16(p + 2 * i);
      }
      break;
    case MessageKind::kType:
      msg.type = {p[0], p[1], {p[2], p[3], p[4]}, p[5], p[6], p[7]};
      break;
    case MessageKind::kChild:
      msg.outlet = p[0];
      for (int i = 0; i < 4; ++i) msg.outlet_q14[i] = static_cast<int16_t>(tg_get_u16(p + 1 + 2 * i));
      break;
  }
  std::memcpy(msg.bytes.data(), m, n);
  msg.length = static_cast<uint8_t>(n);
  return msg;
}

void FrameDecoder::reset() {
  wire_n_ = 0;
  wire_overflow_ = false;
  parts_.clear();
  totals_ = {};
}

void FrameDecoder::feed(const uint8_t* bytes, size_t n, double now, std::vector<Message>& out) {
  totals_.bytes += n;
  for (size_t i = 0; i < n; ++i) {
    if (bytes[i] != 0) {
      if (wire_n_ < wire_.size())
        wire_[wire_n_++] = bytes[i];
      else
        wire_overflow_ = true;
      continue;
    }
    if (wire_n_ > 0 || wire_overflow_) on_wire(now, out);
    wire_n_ = 0;
    wire_overflow_ = false;
  }
}

namespace {

// Decodes the n wire bytes of one frame (delimiter excluded) into m (TG_MSG_MAX): as sent (one COBS
// encoding: POLL/END, version-1 messages; or COBS bytes and the parity), else repaired by the parity.
// Returns the message length (> 0, passed tg_check) or the negative tg_status of the frame as received.
int decode_wire(const uint8_t* w, size_t n, uint8_t* m, bool& repaired, int& attributed_len) {
  repaired = false;
  int status = TG_ERR_COBS;
  int len = tg_cobs_decode(w, n, m, TG_MSG_MAX);
  if (len > 0 && (status = tg_check(m, static_cast<size_t>(len))) == TG_OK) return len;
  if (tg_fec_tagged(w, n)) {  // version 3: packed parity
    len = tg_cobs_decode(w, n - TG_FEC_WIRE, m, TG_MSG_MAX);
    status = len > 0 ? tg_check(m, static_cast<size_t>(len)) : TG_ERR_COBS;
    if (status == TG_OK) return len;
  }
  if (tg_fec_tagged_v2(w, n)) {  // version 2: nibble parity
    const int len2 = tg_cobs_decode(w, n - TG_FEC_WIRE_V2, m, TG_MSG_MAX);
    const int status2 = len2 > 0 ? tg_check(m, static_cast<size_t>(len2)) : TG_ERR_COBS;
    if (status2 == TG_OK) return len2;
    if (len < 0) {
      len = len2;
      status = status2;
    }
  }
  attributed_len = len;
  uint8_t fixed[TG_MSG_MAX];
  if (const FecRepairResult r = fec_repair(w, n, fixed); r.length > 0) {
    repaired = true;
    std::memcpy(m, fixed, static_cast<size_t>(r.length));
    return r.length;
  }
  return status;
}

// Wire lengths (delimiter excluded) of the frames a part sends upward: version-3 messages (COBS adds one
// byte below 254, then the packed parity), version-2 messages (nibble parity), version-1 messages (no
// parity), END last (the shortest).
constexpr size_t kWireLengths[] = {
    TG_COBS_MAX_ENCODED(TG_HEADER_SIZE + TG_DATA_PAYLOAD + TG_TRAILER_SIZE) + TG_FEC_WIRE,
    TG_COBS_MAX_ENCODED(TG_HEADER_SIZE + TG_CHILD_PAYLOAD + TG_TRAILER_SIZE) + TG_FEC_WIRE,
    TG_COBS_MAX_ENCODED(TG_HEADER_SIZE + TG_TYPE_PAYLOAD + TG_TRAILER_SIZE) + TG_FEC_WIRE,
    TG_COBS_MAX_ENCODED(TG_HEADER_SIZE + TG_DATA_PAYLOAD_V2 + TG_TRAILER_SIZE) + TG_FEC_WIRE_V2,
    TG_COBS_MAX_ENCODED(TG_HEADER_SIZE + TG_CHILD_PAYLOAD + TG_TRAILER_SIZE) + TG_FEC_WIRE_V2,
    TG_COBS_MAX_ENCODED(TG_HEADER_SIZE + TG_TYPE_PAYLOAD + TG_TRAILER_SIZE) + TG_FEC_WIRE_V2,
    TG_COBS_MAX_ENCODED(TG_HEADER_SIZE + TG_DATA_PAYLOAD_V1 + TG_TRAILER_SIZE),
    TG_COBS_MAX_ENCODED(TG_END_SIZE)};

}  // namespace

void FrameDecoder::on_wire(double now, std::vector<Message>& out) {
  totals_.frames++;
  if (wire_overflow_) {
    totals_.oversize++;
    return;
  }
  on_wire_bytes(wire_.data(), wire_n_, now, out, 0, true);
}

bool FrameDecoder::on_wire_bytes(const uint8_t* w, size_t n, double now, std::vector<Message>& out, int depth,
                                 bool count) {
  uint8_t m[TG_MSG_MAX];
  bool repaired = false;
  int attributed = -1;
  const int status = decode_wire(w, n, m, repaired, attributed);
  if (status > 0) {
    on_frame(m, status, repaired, now, out);
    return true;
  }
  // Two frames run together: the delimiter between them was lost or changed into another byte. Each
  // frame has a known length, so try the first one at each of them, intact or one byte short; keep the
  // first split whose first frame decodes (possibly repaired), and decode the rest on its own (it may hold
  // another merge), from just after the first frame (the delimiter dropped) or one byte later (changed).
  constexpr size_t kShortest = kWireLengths[std::size(kWireLengths) - 1];
  if (depth < 2 && n >= 2 * kShortest - 1) {
    for (size_t want : kWireLengths)
      for (size_t lost = 0; lost <= 1; ++lost) {
        const size_t first = want - lost;
        if (first + kShortest - 1 > n) continue;
        uint8_t part[TG_MSG_MAX];
        bool rep = false;
        int unused = -1;
        const int len = decode_wire(w, first, part, rep, unused);
        if (len <= 0) continue;
        totals_.split++;
        on_frame(part, len, rep, now, out);
        if (!on_wire_bytes(w + first, n - first, now, out, depth + 1, false) &&
            !(n - first > 1 && on_wire_bytes(w + first + 1, n - first - 1, now, out, depth + 1, false)) && count)
          totals_.cobs_errors++;  // the rest is not a frame
        return true;
      }
  }
  if (!count) return false;
  switch (status) {
    case TG_ERR_COBS:
      totals_.cobs_errors++;
      break;
    case TG_ERR_VERSION:
      totals_.version_errors++;
      break;
    case TG_ERR_KIND:
      totals_.kind_errors++;
      break;
    case TG_ERR_LENGTH:
      totals_.length_errors++;
      break;
    case TG_ERR_LINK_CRC:
      totals_.link_crc_errors++;
      break;
    default:
      totals_.crc_errors++;
      break;
  }
  // Best effort attribution: the creator field of a frame of the right length, if it names a known part.
  if ((status == TG_ERR_CRC || status == TG_ERR_LINK_CRC) && attributed > static_cast<int>(TG_HEADER_SIZE)) {
    auto it = parts_.find(tg_creator_of(m));
    if (it != parts_.end()) it->second.crc_errors++;
  }
  return false;
}

void FrameDecoder::on_frame(const uint8_t* m, int len, bool repaired, double now, std::vector<Message>& out) {
  const size_t n = static_cast<size_t>(len);
  const uint8_t kind = tg_kind_of(m);
  if (kind == TG_KIND_END) {
    totals_.end_frames++;
    return;
  }
  if (kind == TG_KIND_POLL) return;  // our own polls echoed back would land here; not a message
  totals_.accepted++;
  totals_.repaired += repaired;
  Message msg = parse_message(m, n, now);
  totals_.version1 += msg.version == TG_PROTOCOL_VERSION_V1;
  PartCounters& c = parts_[msg.creator];
  bool continuous = false;  // the part's stream goes on from its previous message
  if (c.received > 0) {
    const uint16_t delta = static_cast<uint16_t>(msg.seq - c.last_seq);
    if (now - c.last_seen > kResyncSeconds) {
      c.restarts += msg.seq < c.last_seq;  // back after a detach: no gap is counted across it
    } else if (delta == 0) {
      c.duplicates++;
      continuous = true;
    } else if (delta < 0x8000u) {
      c.lost += delta - 1u;
      continuous = true;
    } else {
      c.restarts++;  // went backwards: a reboot starts again at 0
    }
  }
  c.last_seq = msg.seq;
  c.received++;
  c.version = msg.version;
  switch (msg.kind) {
    case MessageKind::kData:
      c.data++;
      count_sample(c, msg, continuous, out);
      break;
    case MessageKind::kType:
      c.type++;
      break;
    case MessageKind::kChild:
      c.child++;
      break;
  }
  c.last_seen = now;
  out.push_back(msg);
}

void FrameDecoder::count_sample(PartCounters& c, const Message& msg, bool continuous, std::vector<Message>& out) {
  auto interval_to = [&c](double t) {
    const double gap = t - c.last_sample_time;
    c.longest_data_gap = std::max(c.longest_data_gap, gap);
    c.data_gaps += gap > kDataGapSeconds;
    c.last_sample_time = t;
  };
  const bool numbered = msg.version != TG_PROTOCOL_VERSION_V1;
  if (!c.has_sample || !continuous) {  // a new stretch: nothing to compare with
    c.has_sample = true;
    c.samples++;
    c.last_sample = msg.sample;
    c.last_sample_time = msg.time;
    return;
  }
  const uint16_t delta = numbered ? static_cast<uint16_t>(msg.sample - c.last_sample) : 1u;
  if (delta == 0 || delta >= 0x8000u) return;  // the same sample again, or an older one: nothing new
  if (delta >= 2) {
    if (msg.prev_age_ms > 0) {  // the previous sample, lost on its own, comes with this one
      Message r = msg;
      r.recovered = true;
      r.sample = static_cast<uint16_t>(msg.sample - 1u);
      r.raw_angles = msg.prev_raw;
      r.prev_age_ms = 0;
      r.prev_raw = {};
      r.time = std::max(msg.time - msg.prev_age_ms / 1000.0, c.last_sample_time + 1e-6);
      interval_to(r.time);
      out.push_back(r);
      c.samples_recovered++;
      totals_.recovered++;
      c.samples_lost += delta - 2u;
    } else {
      c.samples_lost += delta - 1u;
    }
  }
  interval_to(msg.time);
  c.samples++;
  c.last_sample = msg.sample;
}

}  // namespace tangible::hw
