#include "tg_part.h"

#include <string.h>

/* Wraparound-safe "a is at or after b" on the 32-bit millisecond clock. */
static int reached(uint32_t now, uint32_t when) { return (int32_t)(now - when) >= 0; }

static void send_frame(tg_part* p, uint8_t port, const uint8_t* m, size_t n) {
  uint8_t wire[TG_FRAME_MAX];
  p->ops->send(p->ctx, port, wire, tg_wire_frame(m, n, wire));
}

void tg_part_init(tg_part* p, const tg_part_config* cfg, const tg_board_ops* ops, void* ctx,
                  uint32_t now_ms) {
  memset(p, 0, sizeof *p);
  p->cfg = *cfg;
  if (p->cfg.type.outlets > TG_MAX_OUTLETS) p->cfg.type.outlets = TG_MAX_OUTLETS;
  p->ops = ops;
  p->ctx = ctx;
  p->boot_ms = now_ms;
  p->next_data_ms = now_ms;
  p->next_info_ms = now_ms;
  p->next_cycle_ms = now_ms;
  p->polling = -1;
  p->turn = -1;
  tg_queue_init(&p->queue);
  tg_framer_reset(&p->up_rx);
  for (unsigned i = 0; i < TG_MAX_OUTLETS; ++i) tg_framer_reset(&p->down_rx[i]);
}

static void emit_own(tg_part* p, uint32_t now) {
  uint8_t m[TG_MSG_MAX];
  if (p->cfg.type.part_kind == TG_PART_JOINT && reached(now, p->next_data_ms)) {
    tg_data_info d;
    memset(&d, 0, sizeof d);
    if (p->ops->read_angles) p->ops->read_angles(p->ctx, d.raw);
    d.sample = p->sample++;
    const uint32_t age = now - p->prev_read_ms;
    if (p->has_prev && age > 0 && age <= 255u) {
      d.prev_age_ms = (uint8_t)age;
      memcpy(d.prev_raw, p->prev_raw, sizeof d.prev_raw);
    }
    tg_queue_push(&p->queue, m, tg_build_data(m, p->cfg.id, p->seq++, &d));
    p->has_prev = 1;
    p->prev_read_ms = now;
    memcpy(p->prev_raw, d.raw, sizeof p->prev_raw);
    p->next_data_ms += TG_DATA_PERIOD_MS;
    if (reached(now, p->next_data_ms)) p->next_data_ms = now + TG_DATA_PERIOD_MS; /* fell behind */
  }
  if (reached(now, p->next_info_ms)) {
    tg_queue_push(&p->queue, m, tg_build_type(m, p->cfg.id, p->seq++, &p->cfg.type));
    if (p->cfg.type.part_kind == TG_PART_SPLITTER)
      for (uint8_t k = 0; k < p->cfg.type.outlets; ++k)
        tg_queue_push(&p->queue, m, tg_build_child(m, p->cfg.id, p->seq++, k, p->cfg.outlet_q14[k]));
    const uint32_t period =
        (now - p->boot_ms) < TG_BOOT_PHASE_MS ? TG_BOOT_INFO_PERIOD_MS : TG_INFO_PERIOD_MS;
    p->next_info_ms = now + period;
  }
}

/* Turn `turn` (0 .. outlets - 1) of the cycle polls outlet (first_outlet + turn) mod outlets; -1 ends it. */
static void start_turn(tg_part* p, int8_t turn, uint32_t now) {
  const uint8_t n = p->cfg.type.outlets;
  p->turn = turn;
  if (turn < 0) {
    p->polling = -1;
    p->first_outlet = (uint8_t)((p->first_outlet + 1u) % (n ? n : 1u)); /* the next cycle starts one on */
    return;
  }
  const int8_t outlet = (int8_t)((p->first_outlet + (uint8_t)turn) % n);
  p->polling = outlet;
  uint8_t f[TG_POLL_SIZE];
  /* Ask only for what fits: the parent's queue must not overflow because of its own children; and share
   * the room among the outlets still to poll this cycle, so that a full queue does not starve the last. */
  const uint8_t free = tg_queue_free(&p->queue), left = (uint8_t)(n - (uint8_t)turn);
  const uint8_t budget = (uint8_t)((free + left - 1u) / left);
  p->turn_deadline_ms = now + TG_POLL_TIMEOUT_MS;
  send_frame(p, (uint8_t)outlet, f, tg_build_poll(f, budget));
}

static void next_turn(tg_part* p, uint32_t now) {
  const int8_t next = (int8_t)(p->turn + 1);
  start_turn(p, next < (int8_t)p->cfg.type.outlets ? next : (int8_t)-1, now);
}

void tg_part_tick(tg_part* p, uint32_t now_ms) {
  emit_own(p, now_ms);
  if (p->polling >= 0 && reached(now_ms, p->turn_deadline_ms)) {
    p->stats.poll_timeouts++;
    next_turn(p, now_ms);
  }
  if (p->polling < 0 && reached(now_ms, p->next_cycle_ms)) {
    p->next_cycle_ms += TG_POLL_PERIOD_MS;
    if (reached(now_ms, p->next_cycle_ms)) p->next_cycle_ms = now_ms + TG_POLL_PERIOD_MS;
    start_turn(p, 0, now_ms);
  }
}

static void answer_poll(tg_part* p, uint8_t budget) {
  uint8_t m[TG_MSG_MAX];
  const size_t end_wire = TG_COBS_MAX_ENCODED(TG_END_SIZE) + 1u;
  size_t room = p->ops->tx_room ? p->ops->tx_room(p->ctx, TG_PORT_UP) : (size_t)-1;
  if (room < end_wire) return; /* still sending the last answer: the parent's turn times out */
  room -= end_wire;
  p->stats.polls_answered++;
  for (uint8_t i = 0; i < budget; ++i) {
    size_t n = 0;
    const uint8_t* head = tg_queue_peek(&p->queue, &n);
    if (head == NULL) break;
    const size_t w = tg_wire_size(head, n);
    if (w > room) {
      p->stats.answers_cut++;
      break;
    }
    room -= w;
    n = tg_queue_pop(&p->queue, m);
    send_frame(p, TG_PORT_UP, m, n);
  }
  const uint8_t left = tg_queue_count(&p->queue);
  send_frame(p, TG_PORT_UP, m, tg_build_end(m, p->cfg.id, left));
}

void tg_part_rx(tg_part* p, uint8_t port, uint8_t byte, uint32_t now_ms) {
  uint8_t m[TG_MSG_MAX];
  if (port == TG_PORT_UP) {
    const int n = tg_framer_push(&p->up_rx, byte, m);
    if (n > 0 && tg_check(m, (size_t)n) == TG_OK && tg_kind_of(m) == TG_KIND_POLL) answer_poll(p, m[1]);
    return;
  }
  if (port >= p->cfg.type.outlets) return;
  /* An answer still arriving keeps the turn: it ends with END or after TG_POLL_TIMEOUT_MS of silence
   * (at 250 kbaud a long answer takes longer than that; polling the next outlet meanwhile would talk
   * over it on a shared UART). */
  if (p->polling == (int8_t)port) p->turn_deadline_ms = now_ms + TG_POLL_TIMEOUT_MS;
  const int n = tg_framer_push(&p->down_rx[port], byte, m);
  if (n == 0) return;
  if (n < 0) {
    p->stats.framing++;
    return;
  }
  if (tg_check(m, (size_t)n) != TG_OK) {
    p->stats.rejected++;
    return;
  }
  const uint8_t kind = tg_kind_of(m);
  if (kind == TG_KIND_END) {
    if (p->polling == (int8_t)port) next_turn(p, now_ms);
    return;
  }
  if (kind == TG_KIND_POLL) return; /* a child never polls */
  if (tg_parent_of(m, (size_t)n) == 0) tg_fill_link(m, (size_t)n, p->cfg.id, port);
  tg_queue_push(&p->queue, m, (size_t)n);
  p->stats.relayed++;
}
