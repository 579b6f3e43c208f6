/* Forward error correction of the uplink message frames (protocol version 2).
 *
 * A message frame on an uplink is COBS(message) followed by TG_FEC_WIRE bytes of Reed-Solomon parity and
 * the 0x00 delimiter. The code is RS over GF(256) (primitive polynomial 0x11D, generator roots alpha^0 ..
 * alpha^3, alpha = 2) over the COBS-encoded bytes: TG_FEC_SYMBOLS parity symbols, each sent as two
 * nibble bytes 0xA0 | nibble (high nibble first), so that the parity holds no zero byte and its bytes are
 * recognisable. The parts only compute the parity (a relay checks the CRCs of what it receives and drops
 * a damaged frame); the host (hw/fec_repair.h) corrects substituted and lost bytes with it. */
#ifndef TG_FEC_H
#define TG_FEC_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TG_FEC_SYMBOLS 4u                    /* parity symbols */
#define TG_FEC_WIRE (2u * TG_FEC_SYMBOLS)    /* parity bytes on the wire */
#define TG_FEC_NIBBLE_TAG 0xA0u              /* high nibble of every parity byte */

/* Reed-Solomon parity of n symbols (the COBS-encoded bytes): parity[0] is the coefficient of x^3 of the
 * remainder, so that symbols followed by parity form a codeword (a multiple of the generator). */
void tg_fec_parity(const uint8_t* symbols, size_t n, uint8_t parity[TG_FEC_SYMBOLS]);
/* Appends the parity of wire[0, n) as TG_FEC_WIRE nibble bytes at wire + n; returns n + TG_FEC_WIRE. */
size_t tg_fec_append(uint8_t* wire, size_t n);
/* Whether the last TG_FEC_WIRE of n bytes all carry the parity tag (a frame that may carry parity). */
int tg_fec_tagged(const uint8_t* wire, size_t n);

#ifdef __cplusplus
}
#endif

#endif
