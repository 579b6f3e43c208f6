/* Forward error correction of the uplink message frames (protocol versions 2 and 3).
 *
 * A message frame on an uplink is COBS(message) followed by Reed-Solomon parity and the 0x00 delimiter.
 * The code is RS over GF(256) (primitive polynomial 0x11D, generator roots alpha^0 .. alpha^3, alpha = 2)
 * over the COBS-encoded bytes: TG_FEC_SYMBOLS parity symbols. On the wire they hold no zero byte:
 *   - version 3: the 32 parity bits (parity[0] first, most significant bit first) in TG_FEC_WIRE = 5
 *     bytes of 7 bits each, 0x80 | bits (the last byte's 3 low bits are 0). Byte k carries bits
 *     [7k, 7k + 7): a byte lost or changed there touches one or two symbols (k = 1..3: two).
 *   - version 2 (and version-1 messages a version-2 relay sent on): each symbol as two nibble bytes
 *     0xA0 | nibble, high nibble first (TG_FEC_WIRE_V2 = 8 bytes).
 * The parts only compute the parity (a relay checks the CRCs of what it receives and drops
 * a damaged frame); the host (hw/fec_repair.h) corrects substituted and lost bytes with it. */
#ifndef TG_FEC_H
#define TG_FEC_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TG_FEC_SYMBOLS 4u                    /* parity symbols */
#define TG_FEC_WIRE 5u                       /* version 3: packed parity bytes on the wire */
#define TG_FEC_WIRE_V2 (2u * TG_FEC_SYMBOLS) /* version 2: nibble parity bytes on the wire */
#define TG_FEC_PACKED_TAG 0x80u              /* version 3: top bit of every parity byte */
#define TG_FEC_NIBBLE_TAG 0xA0u              /* version 2: high nibble of every parity byte */

/* Reed-Solomon parity of n symbols (the COBS-encoded bytes): parity[0] is the coefficient of x^3 of the
 * remainder, so that symbols followed by parity form a codeword (a multiple of the generator). */
void tg_fec_parity(const uint8_t* symbols, size_t n, uint8_t parity[TG_FEC_SYMBOLS]);
/* Appends the parity of wire[0, n) as TG_FEC_WIRE packed bytes at wire + n; returns n + TG_FEC_WIRE. */
size_t tg_fec_append(uint8_t* wire, size_t n);
/* The same as TG_FEC_WIRE_V2 nibble bytes (version 2); returns n + TG_FEC_WIRE_V2. */
size_t tg_fec_append_v2(uint8_t* wire, size_t n);
/* The 4 parity symbols from TG_FEC_WIRE packed bytes (their top bits are ignored). */
void tg_fec_unpack(const uint8_t bytes[TG_FEC_WIRE], uint8_t parity[TG_FEC_SYMBOLS]);
/* Whether the last TG_FEC_WIRE of n bytes all carry the packed tag (n > TG_FEC_WIRE). */
int tg_fec_tagged(const uint8_t* wire, size_t n);
/* Whether the last TG_FEC_WIRE_V2 of n bytes all carry the nibble tag (n > TG_FEC_WIRE_V2). */
int tg_fec_tagged_v2(const uint8_t* wire, size_t n);

#ifdef __cplusplus
}
#endif

#endif
