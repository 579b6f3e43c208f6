/* Host board: runs the part firmware inside a host process (the device simulator in hw/). Links are byte
 * buffers that the simulator drains and delivers; the sensors are values the simulator sets. */
#ifndef TG_HOST_BOARD_H
#define TG_HOST_BOARD_H

#include <stddef.h>
#include <stdint.h>

#include "../../part/tg_part.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef TG_HOST_OUT_CAP
#define TG_HOST_OUT_CAP 2048u /* bytes per port between two drains */
#endif

struct tg_host_board;
typedef struct tg_host_board {
  uint16_t raw_angles[4];                            /* what the sensors read now (14-bit) */
  uint8_t out[TG_MAX_OUTLETS + 1u][TG_HOST_OUT_CAP]; /* [0]: inlet (up), [1 + k]: outlet k */
  size_t out_len[TG_MAX_OUTLETS + 1u];
  uint32_t out_overflow; /* bytes lost because the simulator did not drain */
  /* Optional: called each time the firmware reads the sensors (the simulator records ground truth). */
  void (*on_read)(void* user, const struct tg_host_board* b);
  /* Optional: the room of a port's transmit buffer (the simulator's link model); NULL: what is left of
   * out[] until the next drain. */
  size_t (*tx_room)(void* user, const struct tg_host_board* b, uint8_t port);
  void* user;
} tg_host_board;

extern const tg_board_ops tg_host_board_ops;

void tg_host_board_init(tg_host_board* b);
/* Moves up to cap bytes sent on `port` (TG_PORT_UP or an outlet) into dst; returns the count. */
size_t tg_host_board_take(tg_host_board* b, uint8_t port, uint8_t* dst, size_t cap);

#ifdef __cplusplus
}
#endif

#endif
