/* Bounded message queue of a part: FIFO of checked, decoded messages waiting for the parent's poll.
 * Keeps the newest DATA message per creator: a new DATA message from a creator already queued removes the
 * older one and joins at the tail (per-creator order is kept, so the host sees increasing sequence
 * numbers). When full, the oldest message is dropped. Fixed memory: TG_QUEUE_SLOTS x TG_MSG_MAX bytes. */
#ifndef TG_QUEUE_H
#define TG_QUEUE_H

#include <stddef.h>
#include <stdint.h>

#include "../protocol/tg_protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef TG_QUEUE_SLOTS
#define TG_QUEUE_SLOTS 24u
#endif
/* DATA messages of one creator the queue keeps (the newest); a newer one removes the oldest of them. */
#define TG_QUEUE_DATA_PER_CREATOR 2u

typedef struct tg_queue {
  uint8_t bytes[TG_QUEUE_SLOTS][TG_MSG_MAX];
  uint8_t len[TG_QUEUE_SLOTS];
  uint8_t order[TG_QUEUE_SLOTS]; /* slot indices, oldest first */
  uint8_t count;
  uint32_t superseded; /* DATA messages replaced by a newer one of the same creator */
  uint32_t dropped;    /* messages dropped because the queue was full */
} tg_queue;

void tg_queue_init(tg_queue* q);
/* Copies a checked message of n bytes into the queue (policy above). */
void tg_queue_push(tg_queue* q, const uint8_t* m, size_t n);
/* Copies the oldest message into m (TG_MSG_MAX bytes) and removes it; returns its length, 0 if empty. */
size_t tg_queue_pop(tg_queue* q, uint8_t* m);
/* The oldest message without removing it (its length in *n), or NULL when empty. */
static inline const uint8_t* tg_queue_peek(const tg_queue* q, size_t* n) {
  if (q->count == 0) return NULL;
  *n = q->len[q->order[0]];
  return q->bytes[q->order[0]];
}
static inline uint8_t tg_queue_count(const tg_queue* q) { return q->count; }
static inline uint8_t tg_queue_free(const tg_queue* q) { return (uint8_t)(TG_QUEUE_SLOTS - q->count); }

#ifdef __cplusplus
}
#endif

#endif
