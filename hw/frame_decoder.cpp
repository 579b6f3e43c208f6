#include "hw/frame_decoder.h"

#include <cstring>

namespace tangible::hw {

// A part unheard for this long was detached (topology.h); its sequence is not compared across the gap.
constexpr double kResyncSeconds = 2.0;

Message parse_message(const uint8_t* m, size_t n, double now) {
  Message msg;
  msg.kind = static_cast<MessageKind>(tg_kind_of(m));
  msg.creator = tg_creator_of(m);
  msg.seq = tg_seq_of(m);
  msg.parent = tg_parent_of(m, n);
  msg.port = tg_port_of(m, n);
  msg.time = now;
  const uint8_t* p = tg_payload_of(m);
  switch (msg.kind) {
    case MessageKind::kData:
      for (int i = 0; i < 4; ++i) msg.raw_angles[i] = tg_get_u16(p + 2 * i);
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
  tg_framer_reset(&framer_);
  parts_.clear();
  totals_ = {};
}

void FrameDecoder::feed(const uint8_t* bytes, size_t n, double now, std::vector<Message>& out) {
  uint8_t m[TG_MSG_MAX];
  totals_.bytes += n;
  for (size_t i = 0; i < n; ++i) {
    const int len = tg_framer_push(&framer_, bytes[i], m);
    if (len != 0) on_frame(m, len, now, out);
  }
}

void FrameDecoder::on_frame(const uint8_t* m, int len, double now, std::vector<Message>& out) {
  totals_.frames++;
  if (len < 0) {
    (len == TG_ERR_OVERSIZE ? totals_.oversize : totals_.cobs_errors)++;
    return;
  }
  const size_t n = static_cast<size_t>(len);
  const int status = tg_check(m, n);
  if (status != TG_OK) {
    switch (status) {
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
    if ((status == TG_ERR_CRC || status == TG_ERR_LINK_CRC) && n > TG_HEADER_SIZE) {
      auto it = parts_.find(tg_creator_of(m));
      if (it != parts_.end()) it->second.crc_errors++;
    }
    return;
  }
  const uint8_t kind = tg_kind_of(m);
  if (kind == TG_KIND_END) {
    totals_.end_frames++;
    return;
  }
  if (kind == TG_KIND_POLL) return;  // our own polls echoed back would land here; not a message
  totals_.accepted++;
  Message msg = parse_message(m, n, now);
  PartCounters& c = parts_[msg.creator];
  if (c.received > 0) {
    const uint16_t delta = static_cast<uint16_t>(msg.seq - c.last_seq);
    if (now - c.last_seen > kResyncSeconds) {
      c.restarts += msg.seq < c.last_seq;  // back after a detach: no gap is counted across it
    } else if (delta == 0) {
      c.duplicates++;
    } else if (delta < 0x8000u) {
      c.lost += delta - 1u;
    } else {
      c.restarts++;  // went backwards: a reboot starts again at 0
    }
  }
  c.last_seq = msg.seq;
  c.received++;
  switch (msg.kind) {
    case MessageKind::kData:
      c.data++;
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

}  // namespace tangible::hw
