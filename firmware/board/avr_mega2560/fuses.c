/* The DIY part's fuses (ATmega2560), kept in the ELF's .fuse section so that the flashing steps and the
 * emulated boot test (firmware/test/simavr_boot_test.cpp) read the very values a maker writes:
 *   avrdude -p m2560 -c usbasp -U lfuse:w:0xDF:m -U hfuse:w:0xD1:m -U efuse:w:0xFC:m
 * (docs/hardware-diy.md, "Flashing"). The DIY part has NO bootloader: it is flashed over ISP, and the
 * reset vector is the firmware's own (a bootloader waiting for bytes on the inlet would hang a part that
 * is plugged into a polling parent: issue 31; the boot test shows it with Arduino's stk500v2).
 *
 * Bits are active low (0 = programmed). ATmega640/1280/2560 datasheet, "Memory Programming", fuse tables.
 * low  0xDF: CKDIV8 1 (no /8), CKOUT 1, SUT 01, CKSEL 1111 (low-power crystal oscillator, 8-16 MHz):
 *            start-up 16K CK + 14 CK = 1.02 ms at 16 MHz with no extra reset delay ("crystal, BOD
 *            enabled": the brown-out detector holds the chip in reset until VCC is above 4.3 V).
 *            Arduino's 0xFF (SUT 11) adds 65 ms.
 * high 0xD1: OCDEN 1, JTAGEN 1 (JTAG off: PF4..PF7 stay ADC pins), SPIEN 0 (ISP on), WDTON 1,
 *            EESAVE 0 (a chip erase keeps the EEPROM: the part's id and type survive re-flashing),
 *            BOOTSZ 00, BOOTRST 1 (reset to 0x0000: no bootloader runs).
 * ext  0xFC: BODLEVEL 100: brown-out reset at 4.3 V typical (4.1 .. 4.5 V), the minimum for 16 MHz. */
#include <avr/io.h>

#define TG_AVR_LFUSE 0xDFu
#define TG_AVR_HFUSE 0xD1u
#define TG_AVR_EFUSE 0xFCu

FUSES = {.low = TG_AVR_LFUSE, .high = TG_AVR_HFUSE, .extended = TG_AVR_EFUSE};
