#include "tg_protocol.h"

#include <string.h>

static void put_u16(uint8_t* p, uint16_t v) {
  p[0] = (uint8_t)v;
  p[1] = (uint8_t)(v >> 8);
}
static void put_u32(uint8_t* p, uint32_t v) {
  p[0] = (uint8_t)v;
  p[1] = (uint8_t)(v >> 8);
  p[2] = (uint8_t)(v >> 16);
  p[3] = (uint8_t)(v >> 24);
}

static int known_version(uint8_t version) {
  return version == TG_PROTOCOL_VERSION || version == TG_PROTOCOL_VERSION_V2 || version == TG_PROTOCOL_VERSION_V1;
}

int tg_payload_size_v(uint8_t version, uint8_t kind) {
  if (!known_version(version)) return -1;
  switch (kind) {
    case TG_KIND_DATA:
      return (int)(version == TG_PROTOCOL_VERSION      ? TG_DATA_PAYLOAD
                   : version == TG_PROTOCOL_VERSION_V2 ? TG_DATA_PAYLOAD_V2
                                                       : TG_DATA_PAYLOAD_V1);
    case TG_KIND_TYPE:
      return (int)TG_TYPE_PAYLOAD;
    case TG_KIND_CHILD:
      return (int)TG_CHILD_PAYLOAD;
    default:
      return -1;
  }
}

size_t tg_frame_size_v(uint8_t version, uint8_t kind) {
  if (kind == TG_KIND_POLL || kind == TG_KIND_END) {
    if (version != TG_LINK_VERSION) return 0;
    return kind == TG_KIND_POLL ? TG_POLL_SIZE : TG_END_SIZE;
  }
  const int p = tg_payload_size_v(version, kind);
  return p < 0 ? 0 : TG_HEADER_SIZE + (size_t)p + TG_TRAILER_SIZE;
}

/* Header, then the payload already written at m + 7 by the caller, then the trailer. */
static size_t finish_message(uint8_t* m, uint8_t kind, uint32_t creator, uint16_t seq) {
  const size_t p = (size_t)tg_payload_size(kind);
  m[0] = (uint8_t)((TG_PROTOCOL_VERSION << 4) | kind);
  put_u32(m + 1, creator);
  put_u16(m + 5, seq);
  const size_t body = TG_HEADER_SIZE + p;
  put_u32(m + body, tg_crc32c(m, body));
  const size_t n = body + TG_TRAILER_SIZE;
  tg_fill_link(m, n, 0, TG_PORT_EMPTY);
  return n;
}

/* Signed difference a - b of two angles in steps, wrapped to [-8192, 8192). */
static int16_t angle_diff(uint16_t a, uint16_t b) {
  int32_t d = ((int32_t)(a % TG_ANGLE_STEPS) - (int32_t)(b % TG_ANGLE_STEPS)) & (int32_t)(TG_ANGLE_STEPS - 1u);
  if (d >= (int32_t)(TG_ANGLE_STEPS / 2u)) d -= (int32_t)TG_ANGLE_STEPS;
  return (int16_t)d;
}

/* Rounded d / 2^s (half away from zero) as a byte difference. */
static int8_t scaled(int16_t d, uint8_t s) {
  const int16_t half = (int16_t)(s ? 1 << (s - 1) : 0);
  return (int8_t)(d >= 0 ? (d + half) >> s : -((-d + half) >> s));
}

size_t tg_build_data(uint8_t* m, uint32_t creator, uint16_t seq, const tg_data_info* data) {
  uint8_t* p = m + TG_HEADER_SIZE;
  put_u16(p, data->sample);
  for (int i = 0; i < 4; ++i) put_u16(p + 2 + 2 * i, (uint16_t)(data->raw[i] % TG_ANGLE_STEPS));
  int16_t d[4];
  int16_t widest = 0;
  for (int i = 0; i < 4; ++i) {
    d[i] = angle_diff(data->raw[i], data->prev_raw[i]);
    const int16_t a = d[i] < 0 ? (int16_t)-d[i] : d[i];
    if (a > widest) widest = a;
  }
  uint8_t shift = 0;
  while (shift <= TG_PREV_SHIFT_MAX && ((widest + (shift ? 1 << (shift - 1) : 0)) >> shift) > 127) ++shift;
  const int has_prev = data->prev_age_ms > 0 && data->prev_age_ms <= TG_PREV_AGE_MAX && shift <= TG_PREV_SHIFT_MAX;
  p[10] = has_prev ? (uint8_t)(data->prev_age_ms | (shift << 6)) : 0u;
  for (int i = 0; i < 4; ++i) p[11 + i] = has_prev ? (uint8_t)scaled(d[i], shift) : 0u;
  return finish_message(m, TG_KIND_DATA, creator, seq);
}

void tg_data_of(const uint8_t* m, tg_data_info* out) {
  const uint8_t* p = m + TG_HEADER_SIZE;
  out->sample = tg_get_u16(p);
  for (int i = 0; i < 4; ++i) out->raw[i] = tg_get_u16(p + 2 + 2 * i);
  if (tg_version_of(m) == TG_PROTOCOL_VERSION_V2) {
    out->prev_age_ms = p[10];
    for (int i = 0; i < 4; ++i) out->prev_raw[i] = tg_get_u16(p + 11 + 2 * i);
    return;
  }
  out->prev_age_ms = (uint8_t)(p[10] & TG_PREV_AGE_MAX);
  const uint8_t shift = (uint8_t)(p[10] >> 6);
  for (int i = 0; i < 4; ++i) {
    const int32_t back = (int32_t)(int8_t)p[11 + i] * (int32_t)(1 << shift);
    out->prev_raw[i] =
        out->prev_age_ms ? (uint16_t)(((int32_t)out->raw[i] - back) & (int32_t)(TG_ANGLE_STEPS - 1u)) : 0u;
  }
}

size_t tg_wire_frame(const uint8_t* m, size_t n, uint8_t* out) {
  size_t e = tg_cobs_encode(m, n, out) - 1u; /* without the delimiter */
  const uint8_t kind = tg_kind_of(m);
  if (kind == TG_KIND_DATA || kind == TG_KIND_TYPE || kind == TG_KIND_CHILD)
    e = tg_version_of(m) == TG_PROTOCOL_VERSION ? tg_fec_append(out, e) : tg_fec_append_v2(out, e);
  out[e] = 0;
  return e + 1u;
}

size_t tg_wire_size(const uint8_t* m, size_t n) {
  const uint8_t kind = tg_kind_of(m);
  const size_t parity = kind == TG_KIND_DATA || kind == TG_KIND_TYPE || kind == TG_KIND_CHILD
                            ? (tg_version_of(m) == TG_PROTOCOL_VERSION ? TG_FEC_WIRE : TG_FEC_WIRE_V2)
                            : 0u;
  return TG_COBS_MAX_ENCODED(n) + parity + 1u;
}

size_t tg_build_type(uint8_t* m, uint32_t creator, uint16_t seq, const tg_type_info* info) {
  uint8_t* p = m + TG_HEADER_SIZE;
  p[0] = info->part_kind;
  p[1] = info->subtype;
  p[2] = info->colour[0];
  p[3] = info->colour[1];
  p[4] = info->colour[2];
  p[5] = info->fw_major;
  p[6] = info->fw_minor;
  p[7] = info->outlets;
  return finish_message(m, TG_KIND_TYPE, creator, seq);
}

size_t tg_build_child(uint8_t* m, uint32_t creator, uint16_t seq, uint8_t outlet, const int16_t q14[4]) {
  uint8_t* p = m + TG_HEADER_SIZE;
  p[0] = outlet;
  for (int i = 0; i < 4; ++i) put_u16(p + 1 + 2 * i, (uint16_t)q14[i]);
  return finish_message(m, TG_KIND_CHILD, creator, seq);
}

size_t tg_build_poll(uint8_t* f, uint8_t budget) {
  f[0] = (uint8_t)((TG_LINK_VERSION << 4) | TG_KIND_POLL);
  f[1] = budget;
  put_u16(f + 2, tg_crc16(f, 2));
  return TG_POLL_SIZE;
}

size_t tg_build_end(uint8_t* f, uint32_t responder, uint8_t remaining) {
  f[0] = (uint8_t)((TG_LINK_VERSION << 4) | TG_KIND_END);
  put_u32(f + 1, responder);
  f[5] = remaining;
  put_u16(f + 6, tg_crc16(f, 6));
  return TG_END_SIZE;
}

int tg_check(const uint8_t* m, size_t n) {
  if (n == 0) return TG_ERR_EMPTY;
  const uint8_t version = tg_version_of(m), kind = tg_kind_of(m);
  if (!known_version(version)) return TG_ERR_VERSION;
  if (kind < TG_KIND_DATA || kind > TG_KIND_END) return TG_ERR_KIND;
  const size_t want = tg_frame_size_v(version, kind);
  if (want == 0) return TG_ERR_VERSION; /* POLL/END of version 2 or 3: not defined */
  if (n != want) return TG_ERR_LENGTH;
  if (kind == TG_KIND_POLL || kind == TG_KIND_END)
    return tg_crc16(m, n - 2) == tg_get_u16(m + n - 2) ? TG_OK : TG_ERR_CRC;
  const size_t body = n - TG_TRAILER_SIZE;
  if (tg_crc32c(m, body) != tg_get_u32(m + body)) return TG_ERR_CRC;
  if (tg_crc16(m + body, 9) != tg_get_u16(m + n - 2)) return TG_ERR_LINK_CRC;
  if (tg_creator_of(m) == 0) return TG_ERR_KIND;
  return TG_OK;
}

void tg_fill_link(uint8_t* m, size_t n, uint32_t parent, uint8_t port) {
  const size_t body = n - TG_TRAILER_SIZE;
  put_u32(m + body + 4, parent);
  m[body + 8] = port;
  put_u16(m + n - 2, tg_crc16(m + body, 9));
}

void tg_framer_reset(tg_framer* f) {
  f->n = 0;
  f->overflow = 0;
}

int tg_framer_push(tg_framer* f, uint8_t byte, uint8_t* msg) {
  if (byte != 0) {
    if (f->n < sizeof f->buf)
      f->buf[f->n++] = byte;
    else
      f->overflow = 1;
    return 0;
  }
  const uint8_t n = f->n, overflow = f->overflow;
  tg_framer_reset(f);
  if (overflow) return TG_ERR_OVERSIZE;
  if (n == 0) return 0;
  int len = tg_cobs_decode(f->buf, n, msg, TG_MSG_MAX);
  if (len < 0 && tg_fec_tagged_v2(f->buf, n)) len = tg_cobs_decode(f->buf, n - TG_FEC_WIRE_V2, msg, TG_MSG_MAX);
  if (len < 0 && tg_fec_tagged(f->buf, n)) len = tg_cobs_decode(f->buf, n - TG_FEC_WIRE, msg, TG_MSG_MAX);
  if (len < 0) return TG_ERR_COBS;
  return len == 0 ? TG_ERR_EMPTY : len;
}
