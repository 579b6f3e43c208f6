/* Tangible wire protocol, version 3: the single source of truth for the parts' firmware and the host
 * (hw/ includes this file). docs/protocol.md is the prose spec; the layout below is normative.
 *
 * Every frame on a link is COBS-encoded and ends with 0x00. Decoded, a MESSAGE (DATA, TYPE, CHILD) is
 *
 *   off      size  field
 *   0        1     header: (TG_PROTOCOL_VERSION << 4) | kind
 *   1        4     creator id, little endian (never 0)
 *   5        2     sequence number of the creator, little endian (all kinds share one counter; 0 at boot)
 *   7        P     payload (P fixed per kind: tg_payload_size)
 *   7+P      4     end-to-end CRC-32C over bytes [0, 7+P): written by the creator, checked by every relay
 *                  and by the host, never rewritten
 *   11+P     4     parent id (0 = empty: the creator leaves it empty, the first relay fills it in)
 *   15+P     1     port of the parent the creator is plugged into (splitter outlet; 0 below a joint;
 *                  0xFF while empty)
 *   16+P     2     link CRC-16 over bytes [7+P, 16+P) (end-to-end CRC + parent + port): written by the
 *                  creator over the empty link section, rewritten once by the first relay, checked by all
 *
 * POLL (parent -> child):  header, budget (max messages wanted), CRC-16 over the first 2 bytes.
 * END  (child -> parent, closes an answer): header, responder id (4), messages still queued (1), CRC-16.
 * POLL and END keep version 1 in their header (TG_LINK_VERSION): unchanged, so that a version-1 part
 * still answers a version-2 parent.
 *
 * Version 2 changed two things against version 1:
 *   - DATA carries the part's previous sample too: a DATA-only sample number, the four angles, the age
 *     of the previous sample and the previous sample's four angles (payload 19 bytes instead of 8). The
 *     host recovers a lost sample from the next DATA message and keys it at its own time.
 *   - every message frame sent upward carries Reed-Solomon parity after its COBS bytes (tg_fec.h), as 8
 *     nibble bytes.
 * Version 3 (this one) keeps the redundancy and makes it fit a 230400-baud link (docs/protocol.md,
 * "Bandwidth"):
 *   - DATA sends the previous sample as four signed byte differences from this one, scaled by 2^shift
 *     (payload 15 bytes): byte 10 holds the age in ms (bits 0-5, 0 = none) and the shift (bits 6-7).
 *   - the same 4 parity symbols are sent in 5 bytes of 7 bits (0x80 | bits) instead of 8 nibble bytes.
 * Version-1 and version-2 messages are still accepted by tg_check and tg_framer_push, by relays (which
 * send them on with the parity of their version) and by the host.
 */
#ifndef TG_PROTOCOL_H
#define TG_PROTOCOL_H

#include <stddef.h>
#include <stdint.h>

#include "tg_cobs.h"
#include "tg_crc.h"
#include "tg_fec.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TG_PROTOCOL_VERSION 3u    /* messages this firmware builds */
#define TG_PROTOCOL_VERSION_V2 2u /* the previous version, still accepted */
#define TG_PROTOCOL_VERSION_V1 1u /* the first version, still accepted */
#define TG_LINK_VERSION 1u        /* header version of POLL and END (unchanged since version 1) */

enum tg_kind {
  TG_KIND_DATA = 1,  /* four joint angles, 50 Hz */
  TG_KIND_TYPE = 2,  /* part type, colour, firmware version, 2 Hz */
  TG_KIND_CHILD = 3, /* rotation of one splitter outlet, each outlet at 2 Hz */
  TG_KIND_POLL = 4,  /* downlink: "send me what you have" */
  TG_KIND_END = 5    /* uplink: end of an answer */
};

enum tg_part_kind { TG_PART_JOINT = 1, TG_PART_SPLITTER = 2 };

/* Status codes (negative: rejected). */
enum tg_status {
  TG_OK = 0,
  TG_ERR_COBS = -1,     /* not a valid COBS encoding */
  TG_ERR_OVERSIZE = -2, /* longer than any frame (a delimiter was lost) */
  TG_ERR_EMPTY = -3,
  TG_ERR_VERSION = -4,
  TG_ERR_KIND = -5,
  TG_ERR_LENGTH = -6,  /* length does not match the kind */
  TG_ERR_CRC = -7,     /* end-to-end CRC-32C (or the CRC-16 of POLL/END) mismatch */
  TG_ERR_LINK_CRC = -8 /* link-section CRC-16 mismatch */
};

#define TG_HEADER_SIZE 7u
/* DATA (version 3): sample number u16 (0 at boot, DATA only), 4 x u16 raw 14-bit angles (twist1, bend a,
 * bend b, twist2), u8 previous-sample byte (bits 0-5: its age in ms, 0 = none; bits 6-7: shift s), 4 x i8
 * differences d: previous angle = (angle - d * 2^s) mod 16384 (rounded: off by at most 2^(s-1) steps). */
#define TG_DATA_PAYLOAD 15u
#define TG_DATA_PAYLOAD_V2 19u /* version 2: ..., u8 age, the previous sample's 4 x u16 in full */
#define TG_DATA_PAYLOAD_V1 8u  /* version 1: the 4 x u16 angles only */
#define TG_PREV_AGE_MAX 63u    /* version 3: the longest age the previous-sample byte holds (ms) */
#define TG_PREV_SHIFT_MAX 3u   /* version 3: differences up to 127 * 8 steps (22 degrees) */
#define TG_TYPE_PAYLOAD 8u  /* part kind, subtype, r, g, b, fw major, fw minor, outlet count */
#define TG_CHILD_PAYLOAD 9u /* outlet, quaternion w, x, y, z as int16 Q14 */
#define TG_TRAILER_SIZE 11u /* e2e CRC (4) + parent (4) + port (1) + link CRC (2) */
/* Longest message of any accepted version (a version-2 DATA, relayed for an older part): 37. */
#define TG_MSG_MAX (TG_HEADER_SIZE + TG_DATA_PAYLOAD_V2 + TG_TRAILER_SIZE)
#define TG_POLL_SIZE 4u
#define TG_END_SIZE 8u
/* Largest encoded frame on the wire: COBS bytes, parity, delimiter (47: a version-2 DATA). */
#define TG_FRAME_MAX (TG_COBS_MAX_ENCODED(TG_MSG_MAX) + TG_FEC_WIRE_V2 + 1u)
#define TG_PORT_EMPTY 0xFFu
#define TG_SUBTYPE_NONE 0xFFu
#define TG_ANGLE_STEPS 16384u /* 14-bit sensors: one turn */
#define TG_Q14_ONE 16384

typedef struct tg_type_info {
  uint8_t part_kind; /* tg_part_kind */
  uint8_t subtype;   /* splitter type index in the kit; TG_SUBTYPE_NONE for joints */
  uint8_t colour[3]; /* sRGB */
  uint8_t fw_major, fw_minor;
  uint8_t outlets; /* 1 for a joint */
} tg_type_info;

/* Payload size of a message kind of this version (TG_PROTOCOL_VERSION, _V2 or _V1), or -1
 * for POLL/END/unknown kinds or versions. */
int tg_payload_size_v(uint8_t version, uint8_t kind);
static inline int tg_payload_size(uint8_t kind) { return tg_payload_size_v(TG_PROTOCOL_VERSION, kind); }
/* Total decoded length of a frame of this kind and version (POLL/END: TG_LINK_VERSION), or 0. */
size_t tg_frame_size_v(uint8_t version, uint8_t kind);
static inline size_t tg_frame_size(uint8_t kind) {
  return tg_frame_size_v(kind == TG_KIND_POLL || kind == TG_KIND_END ? TG_LINK_VERSION : TG_PROTOCOL_VERSION,
                         kind);
}

/* What a version-2 or version-3 DATA message says. */
typedef struct tg_data_info {
  uint16_t sample;      /* sample number of the creator (DATA only; 0 at boot) */
  uint16_t raw[4];      /* this sample */
  uint8_t prev_age_ms;  /* ms between the previous sample's read and this one's; 0 = no previous sample
                         * (version 3: also when it is older than TG_PREV_AGE_MAX or differs from this one
                         * by more than 127 * 2^TG_PREV_SHIFT_MAX steps on an angle) */
  uint16_t prev_raw[4]; /* the previous sample (sample - 1); version 3: within 2^(shift-1) steps */
} tg_data_info;

/* Builders: write a complete decoded message into m (TG_MSG_MAX bytes) with an empty link section and
 * return its length. */
size_t tg_build_data(uint8_t* m, uint32_t creator, uint16_t seq, const tg_data_info* data);
size_t tg_build_type(uint8_t* m, uint32_t creator, uint16_t seq, const tg_type_info* info);
size_t tg_build_child(uint8_t* m, uint32_t creator, uint16_t seq, uint8_t outlet, const int16_t q14[4]);
size_t tg_build_poll(uint8_t* f, uint8_t budget);
size_t tg_build_end(uint8_t* f, uint32_t responder, uint8_t remaining);

/* Validates a decoded frame of any kind: version (messages: 3, 2 or 1; POLL/END: TG_LINK_VERSION), kind,
 * exact length for that version, CRCs, non-zero creator. Returns TG_OK or a negative tg_status. */
int tg_check(const uint8_t* m, size_t n);

/* Fills the link section of a checked message (parent id, port) and rewrites the link CRC. */
void tg_fill_link(uint8_t* m, size_t n, uint32_t parent, uint8_t port);

/* Field accessors of a checked frame. */
static inline uint8_t tg_kind_of(const uint8_t* m) { return (uint8_t)(m[0] & 0x0Fu); }
static inline uint8_t tg_version_of(const uint8_t* m) { return (uint8_t)(m[0] >> 4); }
static inline uint32_t tg_get_u32(const uint8_t* p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}
static inline uint16_t tg_get_u16(const uint8_t* p) { return (uint16_t)(p[0] | (p[1] << 8)); }
static inline uint32_t tg_creator_of(const uint8_t* m) { return tg_get_u32(m + 1); }
static inline uint16_t tg_seq_of(const uint8_t* m) { return tg_get_u16(m + 5); }
static inline const uint8_t* tg_payload_of(const uint8_t* m) { return m + TG_HEADER_SIZE; }
static inline uint32_t tg_parent_of(const uint8_t* m, size_t n) { return tg_get_u32(m + n - 7); }
static inline uint8_t tg_port_of(const uint8_t* m, size_t n) { return m[n - 3]; }
/* The fields of a checked version-3 or version-2 DATA message (by its header). */
void tg_data_of(const uint8_t* m, tg_data_info* out);

/* The wire bytes of a decoded frame m (n bytes) into out (TG_FRAME_MAX): COBS, then for a message
 * (DATA, TYPE, CHILD) the parity (tg_fec.h) of its version (3: 5 packed bytes; 2 and 1: 8 nibble bytes,
 * as a version-2 relay sent them), then the delimiter. Returns the count. */
size_t tg_wire_frame(const uint8_t* m, size_t n, uint8_t* out);

/* The count tg_wire_frame returns for this decoded frame, without encoding it. */
size_t tg_wire_size(const uint8_t* m, size_t n);

/* Streaming receiver: collects the encoded bytes of one frame until the 0x00 delimiter. */
typedef struct tg_framer {
  uint8_t buf[TG_FRAME_MAX];
  uint8_t n;
  uint8_t overflow; /* current frame exceeded TG_FRAME_MAX: discard until the next delimiter */
} tg_framer;

void tg_framer_reset(tg_framer* f);
/* Feeds one byte. Returns 0 while a frame is incomplete (or on an empty frame), the decoded length (> 0)
 * when a frame ended and decoded into msg (TG_MSG_MAX bytes; not yet tg_check-ed), or a negative
 * tg_status (TG_ERR_COBS, TG_ERR_OVERSIZE) for a frame that cannot be a message. A frame whose bytes are
 * not one COBS encoding but end with tagged parity bytes (8 nibble bytes, else 5 packed ones) is decoded
 * without them (the parity is not checked here: the CRCs decide). */
int tg_framer_push(tg_framer* f, uint8_t byte, uint8_t* msg);

#ifdef __cplusplus
}
#endif

#endif
