#include "tg_queue.h"

#include <string.h>

void tg_queue_init(tg_queue* q) {
  memset(q, 0, sizeof *q);
  for (uint8_t i = 0; i < TG_QUEUE_SLOTS; ++i) q->order[i] = i; /* free slots live past count */
}

static void remove_at(tg_queue* q, uint8_t pos) {
  const uint8_t slot = q->order[pos];
  for (uint8_t i = pos; i + 1u < q->count; ++i) q->order[i] = q->order[i + 1u];
  q->count--;
  q->order[q->count] = slot;
}

void tg_queue_push(tg_queue* q, const uint8_t* m, size_t n) {
  if (n == 0 || n > TG_MSG_MAX) return;
  if (tg_kind_of(m) == TG_KIND_DATA) {
    const uint32_t creator = tg_creator_of(m);
    uint8_t same = 0, oldest = 0;
    for (uint8_t i = 0; i < q->count; ++i) {
      const uint8_t* old = q->bytes[q->order[i]];
      if (tg_kind_of(old) == TG_KIND_DATA && tg_creator_of(old) == creator && same++ == 0) oldest = i;
    }
    if (same >= TG_QUEUE_DATA_PER_CREATOR) {
      remove_at(q, oldest);
      q->superseded++;
    }
  }
  if (q->count == TG_QUEUE_SLOTS) {
    remove_at(q, 0);
    q->dropped++;
  }
  const uint8_t slot = q->order[q->count];
  memcpy(q->bytes[slot], m, n);
  q->len[slot] = (uint8_t)n;
  q->count++;
}

size_t tg_queue_pop(tg_queue* q, uint8_t* m) {
  if (q->count == 0) return 0;
  const uint8_t slot = q->order[0];
  const size_t n = q->len[slot];
  memcpy(m, q->bytes[slot], n);
  remove_at(q, 0);
  return n;
}
