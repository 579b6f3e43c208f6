// custom_baud: a tty at a speed termios has no B-constant for (e.g. 250000 baud, which a 16 MHz AVR
// reaches exactly), through Linux's termios2 / BOTHER.
#pragma once

namespace tangible::hw {

// Sets input and output speed of the tty `fd` to `baud` (keeps the other settings). Returns false when
// the driver refuses, or on systems without termios2.
bool set_custom_baud(int fd, int baud);

// The output speed the tty `fd` is set to, in bits per second (termios2 c_ospeed; for a pseudo-terminal's
// master: its slave's, as the client set it); -1 when it cannot be read.
int tty_baud(int fd);

}  // namespace tangible::hw
