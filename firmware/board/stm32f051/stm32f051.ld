/* STM32F051x8: 64 KB flash, 8 KB RAM. The last flash page holds the part's configuration (id, type). */
MEMORY
{
  FLASH  (rx)  : ORIGIN = 0x08000000, LENGTH = 63K
  CONFIG (r)   : ORIGIN = 0x0800FC00, LENGTH = 1K
  RAM    (rwx) : ORIGIN = 0x20000000, LENGTH = 8K
}
STACK_SIZE = 1024;
ENTRY(tg_reset_handler)
SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH
  .text : { *(.text*) *(.rodata*) . = ALIGN(4); } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  _sidata = LOADADDR(.data);
  .data : { _sdata = .; *(.data*) . = ALIGN(4); _edata = .; } > RAM AT > FLASH
  .bss (NOLOAD) : { _sbss = .; *(.bss*) *(COMMON) . = ALIGN(4); _ebss = .; } > RAM
  .stack (NOLOAD) : { . = ALIGN(8); . = . + STACK_SIZE; _estack = .; } > RAM
  .part_config : { KEEP(*(.part_config)) } > CONFIG
}
