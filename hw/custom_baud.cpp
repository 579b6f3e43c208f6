#include "hw/custom_baud.h"

// Only the kernel's termios2 here: <asm/termbits.h> clashes with glibc's <termios.h>, so this file
// includes no other terminal header.
#if defined(__linux__)
#include <asm/termbits.h>
#include <sys/ioctl.h>
#endif

namespace tangible::hw {

bool set_custom_baud(int fd, int baud) {
#if defined(__linux__) && defined(BOTHER)
  termios2 t{};
  if (ioctl(fd, TCGETS2, &t) != 0) return false;
  t.c_cflag &= ~CBAUD;
  t.c_cflag |= BOTHER;
  t.c_cflag &= ~(CBAUD << IBSHIFT);
  t.c_cflag |= BOTHER << IBSHIFT;
  t.c_ispeed = static_cast<speed_t>(baud);
  t.c_ospeed = static_cast<speed_t>(baud);
  return ioctl(fd, TCSETS2, &t) == 0;
#else
  (void)fd;
  (void)baud;
  return false;
#endif
}

int tty_baud(int fd) {
#if defined(__linux__) && defined(BOTHER)
  termios2 t{};
  if (ioctl(fd, TCGETS2, &t) != 0) return -1;
  return static_cast<int>(t.c_ospeed);
#else
  (void)fd;
  return -1;
#endif
}

}  // namespace tangible::hw
