/* COBS (Consistent Overhead Byte Stuffing): removes every 0x00 from a frame so that 0x00 can delimit
 * frames on the wire. A lost or corrupted byte then costs at most the frame it is in: the receiver
 * resynchronises at the next 0x00. Overhead: 1 byte per 254 bytes of data, plus the delimiter. */
#ifndef TG_COBS_H
#define TG_COBS_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Largest encoding of n bytes, without the delimiter. */
#define TG_COBS_MAX_ENCODED(n) ((n) + (n) / 254u + 1u)

/* Encodes n bytes of `in` into `out` (room for TG_COBS_MAX_ENCODED(n) + 1 bytes) and appends the 0x00
 * delimiter. Returns the number of bytes written, delimiter included. */
size_t tg_cobs_encode(const uint8_t* in, size_t n, uint8_t* out);

/* Decodes n encoded bytes (without the delimiter) into `out` (cap bytes). Returns the decoded length, or
 * -1 if the input is not a valid COBS encoding (a 0x00 inside, a code running past the end) or does not fit.
 */
int tg_cobs_decode(const uint8_t* in, size_t n, uint8_t* out, size_t cap);

#ifdef __cplusplus
}
#endif

#endif
