/* STM32F051 board layer of a part: clocks, 1 ms SysTick, two single-wire half-duplex USARTs at 230400
 * baud (USART1 = inlet towards the host, USART2 = outlets; a splitter selects the outlet with an
 * external analog multiplexer on PB0..PB2, which works because tg_part polls one outlet at a time),
 * and the SPI angle sensors (14-bit magnetic encoders: twist1 on PA4, the 2-D bend sensor on PB3,
 * twist2 on PB4 as chip selects). The part logic itself is firmware/part (the same code the simulator runs).
 */
#include <stddef.h>
#include <stdint.h>

#include "../../part/tg_part.h"
#include "stm32f051.h"

#define TG_BAUD 230400u
#define RX_RING 128u /* power of two */
#define TX_RING 512u

typedef struct {
  volatile uint8_t rx[RX_RING];
  volatile uint16_t rx_head, rx_tail;
  volatile uint8_t tx[TX_RING];
  volatile uint16_t tx_head, tx_tail;
  uint32_t base;
} uart_t;

static uart_t up, down; /* in .bss: the bases are set by board_init */
static volatile uint32_t ms_now;
static volatile uint8_t down_port; /* outlet the multiplexer selects */
static tg_part part;

/* Kept in the last flash page; an erased page (id 0xFFFFFFFF) falls back to a hash of the unique id. */
__attribute__((section(".part_config"), used))
const tg_part_config tg_flash_config = {.id = 0xFFFFFFFFu,
                                        .type = {.part_kind = TG_PART_JOINT,
                                                 .subtype = TG_SUBTYPE_NONE,
                                                 .colour = {230, 25, 75},
                                                 .fw_major = TG_FW_MAJOR,
                                                 .fw_minor = TG_FW_MINOR,
                                                 .outlets = 1},
                                        .outlet_q14 = {{TG_Q14_ONE, 0, 0, 0}}};

void tg_systick_handler(void) { ms_now++; }

static void uart_irq(uart_t* u) {
  const uint32_t isr = USART_ISR(u->base);
  if (isr & USART_ISR_ORE) USART_ICR(u->base) = USART_ICR_ORECF;
  if (isr & USART_ISR_RXNE) {
    const uint8_t b = (uint8_t)USART_RDR(u->base);
    const uint16_t next = (uint16_t)((u->rx_head + 1u) & (RX_RING - 1u));
    if (next != u->rx_tail) {
      u->rx[u->rx_head] = b;
      u->rx_head = next;
    }
  }
  if ((USART_CR1(u->base) & USART_CR1_TXEIE) && (isr & USART_ISR_TXE)) {
    if (u->tx_tail != u->tx_head) {
      USART_TDR(u->base) = u->tx[u->tx_tail];
      u->tx_tail = (uint16_t)((u->tx_tail + 1u) & (TX_RING - 1u));
    } else {
      USART_CR1(u->base) = (USART_CR1(u->base) & ~USART_CR1_TXEIE) | USART_CR1_TCIE;
    }
  }
  if ((USART_CR1(u->base) & USART_CR1_TCIE) && (isr & USART_ISR_TC)) {
    /* Line idle again: release it and listen (single-wire: the receiver is off while sending). */
    USART_ICR(u->base) = USART_ICR_TCCF;
    USART_CR1(u->base) = (USART_CR1(u->base) & ~USART_CR1_TCIE) | USART_CR1_RE;
  }
}

void tg_usart1_handler(void) { uart_irq(&up); }
void tg_usart2_handler(void) { uart_irq(&down); }

static void uart_send(uart_t* u, const uint8_t* bytes, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    const uint16_t next = (uint16_t)((u->tx_head + 1u) & (TX_RING - 1u));
    if (next == u->tx_tail) break; /* full: the rest of the frame is lost, the CRC will tell */
    u->tx[u->tx_head] = bytes[i];
    u->tx_head = next;
  }
  USART_CR1(u->base) = (USART_CR1(u->base) & ~(USART_CR1_RE | USART_CR1_TCIE)) | USART_CR1_TXEIE;
}

static void board_send(void* ctx, uint8_t port, const uint8_t* bytes, size_t n) {
  (void)ctx;
  if (port == TG_PORT_UP) {
    uart_send(&up, bytes, n);
    return;
  }
  if (port != down_port) {
    GPIO_BSRR(GPIOB_BASE) = (0x7u << 16) | (port & 0x7u);
    down_port = port;
  }
  uart_send(&down, bytes, n);
}

static uint16_t spi_word(uint32_t cs_base, uint32_t cs_pin, uint16_t command) {
  GPIO_BSRR(cs_base) = 1u << (cs_pin + 16u);
  while (!(SPI_SR(SPI1_BASE) & SPI_SR_TXE)) {
  }
  SPI_DR16(SPI1_BASE) = command;
  while (!(SPI_SR(SPI1_BASE) & SPI_SR_RXNE)) {
  }
  const uint16_t v = SPI_DR16(SPI1_BASE);
  while (SPI_SR(SPI1_BASE) & SPI_SR_BSY) {
  }
  GPIO_BSRR(cs_base) = 1u << cs_pin;
  return (uint16_t)(v & 0x3FFFu);
}

static void board_read_angles(void* ctx, uint16_t raw[4]) {
  (void)ctx;
  raw[0] = spi_word(GPIOA_BASE, 4, 0xFFFFu); /* twist ring 1: angle register */
  raw[1] = spi_word(GPIOB_BASE, 3, 0xFFFEu); /* bend sensor, axis a */
  raw[2] = spi_word(GPIOB_BASE, 3, 0xFFFDu); /* bend sensor, axis b */
  raw[3] = spi_word(GPIOB_BASE, 4, 0xFFFFu); /* twist ring 2 */
}

/* Free bytes of a port's transmit ring (outlets share the down UART). */
static size_t board_tx_room(void* ctx, uint8_t port) {
  (void)ctx;
  const uart_t* u = port == TG_PORT_UP ? &up : &down;
  return (TX_RING - 1u) - (size_t)((uint16_t)(u->tx_head - u->tx_tail) & (TX_RING - 1u));
}

static const tg_board_ops ops = {board_send, board_read_angles, board_tx_room};

static void uart_init(uart_t* u) {
  USART_BRR(u->base) = (TG_SYSCLK_HZ + TG_BAUD / 2u) / TG_BAUD;
  USART_CR3(u->base) = USART_CR3_HDSEL;
  USART_CR1(u->base) = USART_CR1_UE | USART_CR1_TE | USART_CR1_RE | USART_CR1_RXNEIE;
}

static void board_init(void) {
  RCC_AHBENR |= RCC_AHBENR_IOPAEN | RCC_AHBENR_IOPBEN;
  RCC_APB2ENR |= RCC_APB2ENR_USART1EN | RCC_APB2ENR_SPI1EN;
  RCC_APB1ENR |= RCC_APB1ENR_USART2EN;
  /* PA2 (USART2_TX), PA9 (USART1_TX): AF1, open drain for the shared wire; PA5-7: SPI1 (AF0); PA4 CS out. */
  GPIO_MODER(GPIOA_BASE) = (GPIO_MODER(GPIOA_BASE) &
                            ~((3u << 4) | (3u << 8) | (3u << 10) | (3u << 12) | (3u << 14) | (3u << 18))) |
                           (2u << 4) | (1u << 8) | (2u << 10) | (2u << 12) | (2u << 14) | (2u << 18);
  GPIO_OTYPER(GPIOA_BASE) |= (1u << 2) | (1u << 9);
  GPIO_PUPDR(GPIOA_BASE) |= (1u << 4) | (1u << 18);
  GPIO_AFRL(GPIOA_BASE) = (GPIO_AFRL(GPIOA_BASE) & ~(0xFu << 8)) | (1u << 8);
  GPIO_AFRH(GPIOA_BASE) = (GPIO_AFRH(GPIOA_BASE) & ~(0xFu << 4)) | (1u << 4);
  GPIO_BSRR(GPIOA_BASE) = 1u << 4;
  /* PB0-2: multiplexer select; PB3, PB4: sensor chip selects. */
  GPIO_MODER(GPIOB_BASE) = (GPIO_MODER(GPIOB_BASE) & ~0x3FFu) | 0x155u;
  GPIO_BSRR(GPIOB_BASE) = (1u << 3) | (1u << 4);
  /* SPI1 master, 16-bit frames, mode 1, fPCLK/8 = 1 MHz, software NSS. */
  SPI_CR2(SPI1_BASE) = (0xFu << 8) | (1u << 12);
  SPI_CR1(SPI1_BASE) = (1u << 0) | (1u << 2) | (2u << 3) | (1u << 8) | (1u << 9) | (1u << 6);
  up.base = USART1_BASE;
  down.base = USART2_BASE;
  uart_init(&up);
  uart_init(&down);
  NVIC_ISER = (1u << USART1_IRQn) | (1u << USART2_IRQn);
  SYST_RVR = TG_SYSCLK_HZ / 1000u - 1u;
  SYST_CVR = 0;
  SYST_CSR = 7u; /* processor clock, interrupt, enable */
}

static uint32_t part_id(void) {
  if (tg_flash_config.id != 0xFFFFFFFFu && tg_flash_config.id != 0) return tg_flash_config.id;
  uint32_t h = 2166136261u; /* FNV-1a of the 96-bit unique id */
  const volatile uint8_t* uid = (const volatile uint8_t*)UID_BASE;
  for (int i = 0; i < 12; ++i) h = (h ^ uid[i]) * 16777619u;
  return h ? h : 1u;
}

static int pop(uart_t* u, uint8_t* b) {
  if (u->rx_tail == u->rx_head) return 0;
  *b = u->rx[u->rx_tail];
  u->rx_tail = (uint16_t)((u->rx_tail + 1u) & (RX_RING - 1u));
  return 1;
}

int main(void) {
  board_init();
  tg_part_config cfg = tg_flash_config;
  cfg.id = part_id();
  tg_part_init(&part, &cfg, &ops, 0, ms_now);
  for (;;) {
    uint8_t b;
    while (pop(&up, &b)) tg_part_rx(&part, TG_PORT_UP, b, ms_now);
    while (pop(&down, &b)) tg_part_rx(&part, down_port, b, ms_now);
    tg_part_tick(&part, ms_now);
    __asm volatile("wfi");
  }
}
