/* Cortex-M0 start-up for the STM32F051: vector table, .data copy, .bss clear, then main(). */
#include <stdint.h>

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
int main(void);
void tg_systick_handler(void);
void tg_usart1_handler(void);
void tg_usart2_handler(void);

void tg_reset_handler(void) {
  uint32_t* src = &_sidata;
  for (uint32_t* dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  main();
  for (;;) {
  }
}

static void default_handler(void) {
  for (;;) {
  }
}

__attribute__((section(".isr_vector"), used)) static void (*const vectors[16 + 32])(void) = {
    (void (*)(void))(&_estack), tg_reset_handler, default_handler, /* NMI */
    default_handler,                                               /* HardFault */
    0, 0, 0, 0, 0, 0, 0, default_handler,                          /* SVCall */
    0, 0, default_handler,                                         /* PendSV */
    tg_systick_handler,
    /* IRQ 0..31 */
    default_handler, default_handler, default_handler, default_handler, default_handler, default_handler,
    default_handler, default_handler, default_handler, default_handler, default_handler, default_handler,
    default_handler, default_handler, default_handler, default_handler, default_handler, default_handler,
    default_handler, default_handler, default_handler, default_handler, default_handler, default_handler,
    default_handler, default_handler, default_handler, tg_usart1_handler, /* 27 */
    tg_usart2_handler,                                                    /* 28 */
    default_handler, default_handler, default_handler};
