#include "tg_crc.h"

/* crc32c_nibble[i] = CRC-32C register after shifting nibble i through the reflected polynomial. */
static const uint32_t crc32c_nibble[16] = {
    0x00000000u, 0x105EC76Fu, 0x20BD8EDEu, 0x30E349B1u, 0x417B1DBCu, 0x5125DAD3u, 0x61C69362u, 0x7198540Du,
    0x82F63B78u, 0x92A8FC17u, 0xA24BB5A6u, 0xB21572C9u, 0xC38D26C4u, 0xD3D3E1ABu, 0xE330A81Au, 0xF36E6F75u};

uint32_t tg_crc32c(const uint8_t* data, size_t n) {
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    crc ^= data[i];
    crc = (crc >> 4) ^ crc32c_nibble[crc & 0x0Fu];
    crc = (crc >> 4) ^ crc32c_nibble[crc & 0x0Fu];
  }
  return crc ^ 0xFFFFFFFFu;
}

/* crc16_nibble[i] = CCITT register contribution of high nibble i (non-reflected, poly 0x1021). */
static const uint16_t crc16_nibble[16] = {0x0000, 0x1021, 0x2042, 0x3063, 0x4084, 0x50A5, 0x60C6, 0x70E7,
                                          0x8108, 0x9129, 0xA14A, 0xB16B, 0xC18C, 0xD1AD, 0xE1CE, 0xF1EF};

uint16_t tg_crc16(const uint8_t* data, size_t n) {
  uint16_t crc = 0xFFFFu;
  for (size_t i = 0; i < n; ++i) {
    crc ^= (uint16_t)((uint16_t)data[i] << 8);
    crc = (uint16_t)((crc << 4) ^ crc16_nibble[crc >> 12]);
    crc = (uint16_t)((crc << 4) ^ crc16_nibble[crc >> 12]);
  }
  return crc;
}
