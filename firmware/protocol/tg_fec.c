#include "tg_fec.h"

/* Products with the generator's coefficients g(x) = x^4 + 15 x^3 + 54 x^2 + 120 x + 64 over GF(256)
 * (0x11D), by nibble: fec_mul[k][0][v] = v * g_k, fec_mul[k][1][v] = (v << 4) * g_k. 128 bytes. */
static const uint8_t fec_mul[4][2][16] = {
    {{0x00, 0x0F, 0x1E, 0x11, 0x3C, 0x33, 0x22, 0x2D, 0x78, 0x77, 0x66, 0x69, 0x44, 0x4B, 0x5A, 0x55},
     {0x00, 0xF0, 0xFD, 0x0D, 0xE7, 0x17, 0x1A, 0xEA, 0xD3, 0x23, 0x2E, 0xDE, 0x34, 0xC4, 0xC9, 0x39}},
    {{0x00, 0x36, 0x6C, 0x5A, 0xD8, 0xEE, 0xB4, 0x82, 0xAD, 0x9B, 0xC1, 0xF7, 0x75, 0x43, 0x19, 0x2F},
     {0x00, 0x47, 0x8E, 0xC9, 0x01, 0x46, 0x8F, 0xC8, 0x02, 0x45, 0x8C, 0xCB, 0x03, 0x44, 0x8D, 0xCA}},
    {{0x00, 0x78, 0xF0, 0x88, 0xFD, 0x85, 0x0D, 0x75, 0xE7, 0x9F, 0x17, 0x6F, 0x1A, 0x62, 0xEA, 0x92},
     {0x00, 0xD3, 0xBB, 0x68, 0x6B, 0xB8, 0xD0, 0x03, 0xD6, 0x05, 0x6D, 0xBE, 0xBD, 0x6E, 0x06, 0xD5}},
    {{0x00, 0x40, 0x80, 0xC0, 0x1D, 0x5D, 0x9D, 0xDD, 0x3A, 0x7A, 0xBA, 0xFA, 0x27, 0x67, 0xA7, 0xE7},
     {0x00, 0x74, 0xE8, 0x9C, 0xCD, 0xB9, 0x25, 0x51, 0x87, 0xF3, 0x6F, 0x1B, 0x4A, 0x3E, 0xA2, 0xD6}}};

static uint8_t fec_times(unsigned k, uint8_t v) { return (uint8_t)(fec_mul[k][0][v & 0x0Fu] ^ fec_mul[k][1][v >> 4]); }

void tg_fec_parity(const uint8_t* symbols, size_t n, uint8_t parity[TG_FEC_SYMBOLS]) {
  uint8_t r0 = 0, r1 = 0, r2 = 0, r3 = 0;
  for (size_t i = 0; i < n; ++i) {
    const uint8_t fb = (uint8_t)(symbols[i] ^ r0);
    r0 = (uint8_t)(r1 ^ fec_times(0, fb));
    r1 = (uint8_t)(r2 ^ fec_times(1, fb));
    r2 = (uint8_t)(r3 ^ fec_times(2, fb));
    r3 = fec_times(3, fb);
  }
  parity[0] = r0;
  parity[1] = r1;
  parity[2] = r2;
  parity[3] = r3;
}

size_t tg_fec_append(uint8_t* wire, size_t n) {
  uint8_t p[TG_FEC_SYMBOLS];
  tg_fec_parity(wire, n, p);
  const uint32_t bits = ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | p[3];
  for (unsigned k = 0; k < TG_FEC_WIRE; ++k) {
    const unsigned at = 7u * k; /* bits [at, at + 7) counted from the most significant */
    const uint32_t seven = at + 7u <= 32u ? bits >> (25u - at) : bits << (at - 25u);
    wire[n + k] = (uint8_t)(TG_FEC_PACKED_TAG | (seven & 0x7Fu));
  }
  return n + TG_FEC_WIRE;
}

void tg_fec_unpack(const uint8_t bytes[TG_FEC_WIRE], uint8_t parity[TG_FEC_SYMBOLS]) {
  uint32_t bits = 0;
  for (unsigned k = 0; k < TG_FEC_WIRE; ++k) {
    const unsigned at = 7u * k;
    const uint32_t seven = (uint32_t)(bytes[k] & 0x7Fu);
    bits |= at + 7u <= 32u ? seven << (25u - at) : seven >> (at - 25u);
  }
  for (unsigned j = 0; j < TG_FEC_SYMBOLS; ++j) parity[j] = (uint8_t)(bits >> (24u - 8u * j));
}

size_t tg_fec_append_v2(uint8_t* wire, size_t n) {
  uint8_t p[TG_FEC_SYMBOLS];
  tg_fec_parity(wire, n, p);
  for (unsigned k = 0; k < TG_FEC_SYMBOLS; ++k) {
    wire[n + 2 * k] = (uint8_t)(TG_FEC_NIBBLE_TAG | (p[k] >> 4));
    wire[n + 2 * k + 1] = (uint8_t)(TG_FEC_NIBBLE_TAG | (p[k] & 0x0Fu));
  }
  return n + TG_FEC_WIRE_V2;
}

int tg_fec_tagged(const uint8_t* wire, size_t n) {
  if (n <= TG_FEC_WIRE) return 0;
  for (size_t i = n - TG_FEC_WIRE; i < n; ++i)
    if (!(wire[i] & TG_FEC_PACKED_TAG)) return 0;
  return 1;
}

int tg_fec_tagged_v2(const uint8_t* wire, size_t n) {
  if (n <= TG_FEC_WIRE_V2) return 0;
  for (size_t i = n - TG_FEC_WIRE_V2; i < n; ++i)
    if ((wire[i] & 0xF0u) != TG_FEC_NIBBLE_TAG) return 0;
  return 1;
}
