#include "tg_host_board.h"

#include <string.h>

static size_t slot_of(uint8_t port) { return port == TG_PORT_UP ? 0u : (size_t)port + 1u; }

static void host_send(void* ctx, uint8_t port, const uint8_t* bytes, size_t n) {
  tg_host_board* b = (tg_host_board*)ctx;
  const size_t s = slot_of(port);
  if (s > TG_MAX_OUTLETS) return;
  const size_t room = TG_HOST_OUT_CAP - b->out_len[s];
  const size_t k = n < room ? n : room;
  memcpy(b->out[s] + b->out_len[s], bytes, k);
  b->out_len[s] += k;
  b->out_overflow += (uint32_t)(n - k);
}

static void host_read_angles(void* ctx, uint16_t raw[4]) {
  const tg_host_board* b = (const tg_host_board*)ctx;
  for (int i = 0; i < 4; ++i) raw[i] = b->raw_angles[i];
  if (b->on_read) b->on_read(b->user, b);
}

static size_t host_tx_room(void* ctx, uint8_t port) {
  const tg_host_board* b = (const tg_host_board*)ctx;
  const size_t s = slot_of(port);
  if (s > TG_MAX_OUTLETS) return 0;
  const size_t left = TG_HOST_OUT_CAP - b->out_len[s];
  if (!b->tx_room) return left;
  const size_t r = b->tx_room(b->user, b, port);
  return r < left ? r : left;
}

const tg_board_ops tg_host_board_ops = {host_send, host_read_angles, host_tx_room};

void tg_host_board_init(tg_host_board* b) { memset(b, 0, sizeof *b); }

size_t tg_host_board_take(tg_host_board* b, uint8_t port, uint8_t* dst, size_t cap) {
  const size_t s = slot_of(port);
  if (s > TG_MAX_OUTLETS) return 0;
  const size_t k = b->out_len[s] < cap ? b->out_len[s] : cap;
  memcpy(dst, b->out[s], k);
  memmove(b->out[s], b->out[s] + k, b->out_len[s] - k);
  b->out_len[s] -= k;
  return k;
}
