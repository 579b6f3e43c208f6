// custom_baud: a tty at a speed termios has no B-constant for (e.g. 250000 baud, which a 16 MHz AVR
// reaches exactly), through Linux's termios2 / BOTHER.
#pragma once

namespace tangible::hw {

// Sets input and output speed of the tty `fd` to `baud` (keeps the other settings). Returns false when
// the driver refuses, or on systems without termios2.
bool set_custom_baud(int fd, int baud);

}  // namespace tangible::hw
