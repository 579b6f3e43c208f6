/* Emulated firmware test: the protocol, queue and relay code built for a Cortex-M0 and run in
 * `qemu-system-arm -M microbit`. Three parts (joint -> splitter -> joint, wired through host-board
 * byte buffers, all inside the emulated CPU) are polled by a "host" loop; the test checks what reaches
 * the host, that a corrupted byte is caught by the relay, and reports pass/fail by semihosting SYS_EXIT. */
#include <stdint.h>
#include <string.h>

#include "../board/host/tg_host_board.h"
#include "../part/tg_part.h"
#include "../protocol/tg_protocol.h"

/* --- semihosting (ARM: bkpt 0xAB, r0 = operation, r1 = argument) --- */
static int semihost(int op, const void* arg) {
  register int r0 __asm("r0") = op;
  register const void* r1 __asm("r1") = arg;
  __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}
static void print(const char* s) { semihost(0x04, s); } /* SYS_WRITE0 */
static void finish(int pass) {
  print(pass ? "qemu firmware test: PASS\n" : "qemu firmware test: FAIL\n");
  /* SYS_EXIT: ADP_Stopped_ApplicationExit exits qemu with 0, RunTimeErrorUnknown with 1. */
  semihost(0x18, (const void*)(pass ? 0x20026 : 0x20023));
  for (;;) {
  }
}

static int failures;
static void check(int ok, const char* what) {
  if (!ok) {
    print("  failed: ");
    print(what);
    print("\n");
    failures++;
  }
}

/* --- startup --- */
extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int main(void);
void tg_reset_handler(void) {
  uint32_t* src = &_sidata;
  for (uint32_t* dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  main();
  finish(0);
}
static void fault_handler(void) {
  print("hard fault\n");
  finish(0);
}
__attribute__((section(".isr_vector"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(&_estack), tg_reset_handler, fault_handler, fault_handler};

/* --- the device: J (root) -> S (2 outlets) -> K at outlet 1 --- */
enum { J, S, K, N };
static tg_part parts[N];
static tg_host_board boards[N];
static const int parent_of[N] = {-1, J, S};
static const uint8_t port_of[N] = {0, 0, 1};
static uint8_t buf[TG_HOST_OUT_CAP];
static int corrupt_next_k; /* flip one byte on the K -> S link */

static void route(uint32_t ms, uint8_t* host, size_t* host_len) {
  for (int round = 0; round < 8; ++round) {
    for (int i = 0; i < N; ++i) {
      size_t n = tg_host_board_take(&boards[i], TG_PORT_UP, buf, sizeof buf);
      if (n && i == K && corrupt_next_k) {
        buf[n / 2] ^= 0x10;
        corrupt_next_k = 0;
      }
      for (size_t b = 0; b < n; ++b) {
        if (parent_of[i] < 0) {
          if (*host_len < 3072u) host[(*host_len)++] = buf[b];
        } else {
          tg_part_rx(&parts[parent_of[i]], port_of[i], buf[b], ms);
        }
      }
      for (uint8_t port = 0; port < parts[i].cfg.type.outlets; ++port) {
        n = tg_host_board_take(&boards[i], port, buf, sizeof buf);
        for (int c = 0; c < N; ++c)
          if (parent_of[c] == i && port_of[c] == port)
            for (size_t b = 0; b < n; ++b) tg_part_rx(&parts[c], TG_PORT_UP, buf[b], ms);
      }
    }
  }
}

static uint8_t host_bytes[3072];

int main(void) {
  print("qemu firmware test: Cortex-M0\n");
  check(tg_crc32c((const uint8_t*)"123456789", 9) == 0xE3069283u, "CRC-32C check value");
  check(tg_crc16((const uint8_t*)"123456789", 9) == 0x29B1u, "CRC-16 check value");
  {
    const uint8_t in[6] = {0, 1, 0, 0, 2, 0};
    uint8_t enc[16], dec[16];
    const size_t e = tg_cobs_encode(in, 6, enc);
    int zeros = 0;
    for (size_t i = 0; i + 1 < e; ++i) zeros += enc[i] == 0;
    check(zeros == 0 && enc[e - 1] == 0, "COBS removes zeros");
    check(tg_cobs_decode(enc, e - 1, dec, sizeof dec) == 6 && memcmp(in, dec, 6) == 0, "COBS round trip");
  }
  {
    static tg_queue q;
    uint8_t m[TG_MSG_MAX];
    tg_data_info d;
    memset(&d, 0, sizeof d);
    d.raw[0] = 1;
    tg_queue_init(&q);
    for (uint16_t s = 0; s < 3; ++s) tg_queue_push(&q, m, tg_build_data(m, 7, s, &d));
    check(tg_queue_count(&q) == TG_QUEUE_DATA_PER_CREATOR && q.superseded == 1, "queue keeps the newest two DATA per creator");
    check(tg_queue_pop(&q, m) > 0 && tg_seq_of(m) == 1 && tg_queue_pop(&q, m) > 0 && tg_seq_of(m) == 2,
          "queue keeps the newest, in order");
  }

  const uint32_t ids[N] = {0x11111111u, 0x22222222u, 0x33333333u};
  for (int i = 0; i < N; ++i) {
    tg_part_config c;
    memset(&c, 0, sizeof c);
    c.id = ids[i];
    c.type.part_kind = i == S ? TG_PART_SPLITTER : TG_PART_JOINT;
    c.type.subtype = i == S ? 1 : TG_SUBTYPE_NONE;
    c.type.outlets = i == S ? 2 : 1;
    c.outlet_q14[0][0] = c.outlet_q14[1][0] = TG_Q14_ONE;
    tg_host_board_init(&boards[i]);
    boards[i].raw_angles[0] = (uint16_t)(1000 * (i + 1));
    tg_part_init(&parts[i], &c, &tg_host_board_ops, &boards[i], 0);
  }
  {
    /* Version 3 layout: the previous sample as differences; the packed parity is zero-free and tagged. */
    uint8_t m[TG_MSG_MAX], wire[TG_FRAME_MAX], back[TG_MSG_MAX];
    tg_data_info d;
    memset(&d, 0, sizeof d);
    d.sample = 9;
    d.raw[1] = 4000;
    d.prev_age_ms = 20;
    d.prev_raw[1] = 3990;
    const size_t n = tg_build_data(m, 7, 3, &d);
    const size_t w = tg_wire_frame(m, n, wire);
    int zeros = 0;
    for (size_t i = 0; i + 1 < w; ++i) zeros += wire[i] == 0;
    check(n == 33 && w == 34 + TG_FEC_WIRE + 1 && zeros == 0 && tg_fec_tagged(wire, w - 1), "v3 DATA frame");
    tg_framer f;
    tg_framer_reset(&f);
    int got = 0;
    for (size_t i = 0; i < w; ++i) got = tg_framer_push(&f, wire[i], back);
    tg_data_info e;
    tg_data_of(back, &e);
    check(got == 33 && tg_check(back, 33) == TG_OK && e.sample == 9 && e.prev_age_ms == 20 &&
              e.prev_raw[1] == 3990 && e.raw[1] == 4000,
          "v3 DATA round trip (sample number, previous sample)");
  }
  uint8_t poll[TG_FRAME_MAX], m[TG_POLL_SIZE];
  const size_t poll_len = tg_cobs_encode(m, tg_build_poll(m, 24), poll);
  int data_from[N] = {0, 0, 0}, type_from[N] = {0, 0, 0}, child = 0, bad_link = 0, bad_prev = 0;
  int last_sample[N] = {-1, -1, -1};
  tg_framer host_rx;
  tg_framer_reset(&host_rx);
  for (uint32_t ms = 1; ms <= 400; ++ms) {
    size_t host_len = 0;
    if (ms == 200) corrupt_next_k = 1;
    if (ms % 5 == 0)
      for (size_t b = 0; b < poll_len; ++b) tg_part_rx(&parts[J], TG_PORT_UP, poll[b], ms);
    for (int i = 0; i < N; ++i) tg_part_tick(&parts[i], ms);
    route(ms, host_bytes, &host_len);
    for (size_t b = 0; b < host_len; ++b) {
      uint8_t msg[TG_MSG_MAX];
      const int n = tg_framer_push(&host_rx, host_bytes[b], msg);
      if (n <= 0 || tg_check(msg, (size_t)n) != TG_OK) continue;
      const uint8_t kind = tg_kind_of(msg);
      if (kind == TG_KIND_END || kind == TG_KIND_POLL) continue;
      int who = -1;
      for (int i = 0; i < N; ++i)
        if (tg_creator_of(msg) == ids[i]) who = i;
      if (who < 0) {
        bad_link++;
        continue;
      }
      const uint32_t want_parent = parent_of[who] < 0 ? 0 : ids[parent_of[who]];
      const uint8_t want_port = parent_of[who] < 0 ? TG_PORT_EMPTY : port_of[who];
      if (tg_parent_of(msg, (size_t)n) != want_parent || tg_port_of(msg, (size_t)n) != want_port) bad_link++;
      if (kind == TG_KIND_DATA) {
        data_from[who]++;
        tg_data_info d;
        tg_data_of(msg, &d);
        if (tg_version_of(msg) != TG_PROTOCOL_VERSION || d.raw[0] != 1000u * (uint16_t)(who + 1)) bad_link++;
        /* Each DATA repeats the previous sample, about 20 ms old (none in the very first one). */
        if (last_sample[who] >= 0 && (d.prev_age_ms + 2u < TG_DATA_PERIOD_MS || d.prev_age_ms > TG_DATA_PERIOD_MS + 2u || d.prev_raw[0] != d.raw[0])) bad_prev++;
        last_sample[who] = d.sample;
      }
      if (kind == TG_KIND_TYPE) type_from[who]++;
      if (kind == TG_KIND_CHILD) child++;
    }
  }
  check(data_from[J] >= 15 && data_from[K] >= 15, "DATA of both joints reaches the host at ~50 Hz");
  check(data_from[S] == 0, "a splitter sends no DATA");
  check(type_from[J] > 0 && type_from[S] > 0 && type_from[K] > 0, "TYPE of every part reaches the host");
  check(child > 0, "CHILD messages of the splitter reach the host");
  check(bad_link == 0, "parent ids, ports and angles as wired");
  check(bad_prev == 0, "every DATA carries the previous sample with its age");
  check(parts[S].stats.rejected + parts[S].stats.framing == 1, "the splitter caught the corrupted byte");
  finish(failures == 0);
  return 0;
}
