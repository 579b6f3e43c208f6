/* CRCs of the wire protocol (docs/protocol.md).
 *  - tg_crc32c: CRC-32C (Castagnoli, reflected poly 0x82F63B78, init and xorout 0xFFFFFFFF); check value of
 *    "123456789" is 0xE3069283. The end-to-end CRC of every message: Hamming distance 6 up to 5243 bits.
 *  - tg_crc16: CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection); check value 0x29B1. Protects
 *    the link section of messages and the short POLL/END frames.
 * Nibble tables (64 + 32 bytes of flash) keep them fast on a Cortex-M0 without a 1 KB table. */
#ifndef TG_CRC_H
#define TG_CRC_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

uint32_t tg_crc32c(const uint8_t* data, size_t n);
uint16_t tg_crc16(const uint8_t* data, size_t n);

#ifdef __cplusplus
}
#endif

#endif
