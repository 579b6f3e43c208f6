// Emulated-chip boot test of the DIY part (issue 31): does a part start answering while its parent polls?
// The DIY part has no bootloader (ISP flashing; fuses in firmware/board/avr_mega2560/fuses.c). This test
// runs the very ELF a maker flashes on emulated ATmega2560s (simavr, 16 MHz, 250 kbaud links timed by
// the emulated UARTs) and checks, on the emulated clock:
//   1. the ELF's fuses: reset to 0x0000 (no bootloader), brown-out at 4.3 V, start-up without the 65 ms
//      delay;
//   2. power-on of the base part J while the host polls from the first millisecond (the host opening
//      the port resets the board): J answers and the host has it attached within kBaseAttachMs;
//   3. hot plug: a joint K powered at kPlugS on J's outlet 0 while J polls it every 5 ms: the host has K
//      attached (parent J, outlet 0, type known) within kChildAttachMs of K's power-on.
// With --stk500v2 HEX (Arduino's Mega bootloader, Debian package arduino-core-avr, loaded into the boot
// section with BOOTRST programmed, as on an Arduino Mega board) it is the negative check instead:
//   4. control: with silence on its inlet the bootloader does reach the application (it runs, it times
//      out), at a measured time;
//   5. A: K with stk500v2 plugged at kPlugS into a running J (no bootloader) that polls it: K is not
//      attached within kHangS and is still in its bootloader (program counter in the boot section);
//      B: J with stk500v2 powered while the host polls from 1 ms: not attached within kHangS, still in its
//      bootloader.
// --expect-attach with --stk500v2 applies the checks of 2 and 3 to the bootloader configuration (it must
// fail; kept to show the failure, not registered as a test).
//
// Usage: tangible_simavr_boot_test PART.elf [--stk500v2 stk500boot_v2_mega2560.hex [--expect-attach]]
// Exit 0 = pass; prints every check.
#include <simavr/avr_eeprom.h>
#include <simavr/avr_uart.h>
#include <simavr/sim_avr.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_hex.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hw/host_link.h"

namespace {

constexpr uint32_t kClockHz = 16000000;
constexpr uint64_t kSliceCycles = 64;          // lock-step granularity (4 us)
constexpr uint32_t kBootSectionByte = 0x3E000;  // BOOTSZ 00: 4096 words at the top of the 256 KB flash
constexpr double kPlugS = 0.2;                  // K is plugged into the running device at 0.2 s
constexpr double kBaseAttachMs = 20.0;          // stated: the base part attached 20 ms after power-on
constexpr double kChildAttachMs = 25.0;         // stated: a plugged child attached 25 ms after power-on
constexpr double kHangS = 3.0;                  // negative check: nobody attaches for 3 s with stk500v2
constexpr double kBootTimeoutMaxS = 12.0;       // control: the bootloader must leave within 12 s of silence

int failures = 0;
void check(bool ok, const std::string& what) {
  std::printf("  %s %s\n", ok ? "ok:    " : "FAILED:", what.c_str());
  if (!ok) ++failures;
}

std::string fmt(const char* f, double a, double b = 0.0, double c = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

// The boot section image (byte address, bytes) of an Intel HEX bootloader.
struct BootImage {
  uint32_t base = 0;
  std::vector<uint8_t> bytes;
};

std::optional<BootImage> read_boot_image(const char* path) {
  ihex_chunk_p chunks = nullptr;
  const int n = read_ihex_chunks(path, &chunks);
  if (n <= 0) return std::nullopt;
  BootImage img;
  img.base = chunks[0].baseaddr;
  for (int i = 0; i < n; ++i) {
    const uint32_t end = chunks[i].baseaddr + chunks[i].size;
    if (chunks[i].baseaddr < img.base) {
      free_ihex_chunks(chunks);
      return std::nullopt;  // not one block above its first record
    }
    if (end - img.base > img.bytes.size()) img.bytes.resize(end - img.base, 0xFF);
    std::memcpy(img.bytes.data() + (chunks[i].baseaddr - img.base), chunks[i].data, chunks[i].size);
  }
  free_ihex_chunks(chunks);
  return img;
}

struct Chip;
struct Wire {  // bytes written to `uart` output of one chip arrive at `to_uart` of `to` (if it is powered)
  Chip* to = nullptr;
  char to_uart = '0';
};

struct Chip {
  std::string name;
  uint32_t id = 0;
  avr_t* avr = nullptr;
  double power_on_s = 0.0;  // emulated seconds of the device clock when the chip gets power
  bool powered = false;
};

void on_wire(avr_irq_t*, uint32_t value, void* param) {
  Wire* w = static_cast<Wire*>(param);
  if (!w->to->powered) return;  // an unplugged or unpowered chip hears nothing
  avr_raise_irq(avr_io_getirq(w->to->avr, AVR_IOCTL_UART_GETIRQ(w->to_uart), UART_IRQ_INPUT), value & 0xFF);
}

void on_host(avr_irq_t*, uint32_t value, void* param) {
  static_cast<std::vector<uint8_t>*>(param)->push_back(static_cast<uint8_t>(value));
}

// A joint's tg_part_config in EEPROM (packed, little endian): id, joint, colour, one outlet, identity.
std::vector<uint8_t> joint_eeprom(uint32_t id) {
  std::vector<uint8_t> e(52, 0);
  for (int i = 0; i < 4; ++i) e[i] = static_cast<uint8_t>(id >> (8 * i));
  e[4] = TG_PART_JOINT;
  e[5] = TG_SUBTYPE_NONE;
  e[6] = 200, e[7] = 100, e[8] = 0;
  e[11] = 1;
  for (int k = 0; k < 5; ++k) {
    e[12 + 8 * k] = static_cast<uint8_t>(TG_Q14_ONE & 0xFF);
    e[13 + 8 * k] = static_cast<uint8_t>(TG_Q14_ONE >> 8);
  }
  return e;
}

bool make_chip(Chip& c, elf_firmware_t& fw, const BootImage* boot) {
  c.avr = avr_make_mcu_by_name("atmega2560");
  if (!c.avr) return false;
  avr_init(c.avr);
  fw.frequency = kClockHz;
  avr_load_firmware(c.avr, &fw);
  c.avr->frequency = kClockHz;
  c.avr->vcc = c.avr->avcc = c.avr->aref = 5000;
  c.avr->log = 0;
  c.avr->sleep = [](avr_t*, avr_cycle_count_t) {};  // emulated time only
  for (char u = '0'; u <= '3'; ++u) {
    uint32_t flags = 0;  // no console echo, no host sleeps while the firmware polls the UART
    avr_ioctl(c.avr, AVR_IOCTL_UART_SET_FLAGS(u), &flags);
  }
  std::vector<uint8_t> ee = joint_eeprom(c.id);
  avr_eeprom_desc_t d{ee.data(), 0, static_cast<uint32_t>(ee.size())};
  avr_ioctl(c.avr, AVR_IOCTL_EEPROM_SET, &d);
  if (boot) {
    // What an Arduino Mega board carries: the bootloader in the boot section and BOOTRST programmed
    // (Arduino's high fuse 0xD8), so the chip starts there after every reset.
    std::memcpy(c.avr->flash + boot->base, boot->bytes.data(), boot->bytes.size());
    c.avr->reset_pc = boot->base;
    c.avr->pc = boot->base;
  }
  return true;
}

struct Outcome {
  double base_first_byte_s = -1;  // J's first byte to the host
  double base_attached_s = -1;    // the host's first accepted message from J
  double child_attached_s = -1;   // ... from K
  bool child_parent_ok = false;   // K's messages name J, outlet 0
  bool child_type_known = false;
  uint32_t base_pc = 0, child_pc = 0;
};

// J (base, powered at 0 s, host polls it every 5 ms from 1 ms) and, if `with_child`, K on J's outlet 0,
// powered at kPlugS; each with its bootloader image or none. Runs `seconds` of device time.
std::optional<Outcome> run_device(elf_firmware_t& fw, const BootImage* base_boot, const BootImage* child_boot,
                                  bool with_child, double seconds) {
  std::array<Chip, 2> chips;
  chips[0].name = "J", chips[0].id = 0x1D1A00B0u, chips[0].power_on_s = 0.0;
  chips[1].name = "K", chips[1].id = 0x1D1A00B1u, chips[1].power_on_s = kPlugS;
  const int n = with_child ? 2 : 1;
  for (int i = 0; i < n; ++i)
    if (!make_chip(chips[i], fw, i == 0 ? base_boot : child_boot)) return std::nullopt;
  std::vector<uint8_t> to_host;
  avr_irq_register_notify(avr_io_getirq(chips[0].avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), on_host,
                          &to_host);
  Wire down{&chips[1], '0'}, up{&chips[0], '1'};
  if (with_child) {
    avr_irq_register_notify(avr_io_getirq(chips[0].avr, AVR_IOCTL_UART_GETIRQ('1'), UART_IRQ_OUTPUT), on_wire,
                            &down);
    avr_irq_register_notify(avr_io_getirq(chips[1].avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT), on_wire,
                            &up);
  }
  tangible::hw::HostLink host;
  const std::vector<uint8_t> poll = tangible::hw::HostLink::poll_frame(24);
  const uint64_t end = static_cast<uint64_t>(seconds * kClockHz);
  const uint64_t poll_every = kClockHz / 200;  // 5 ms
  uint64_t next_poll = kClockHz / 1000;        // the first poll at 1 ms
  Outcome out;
  for (uint64_t t = kSliceCycles; t <= end; t += kSliceCycles) {
    const double now = static_cast<double>(t) / kClockHz;
    for (int i = 0; i < n; ++i) {
      Chip& c = chips[i];
      if (now < c.power_on_s) continue;
      c.powered = true;
      const uint64_t local = t - static_cast<uint64_t>(c.power_on_s * kClockHz);  // cycles since power-on
      while (c.avr->cycle < local) {
        const int state = avr_run(c.avr);
        if (state == cpu_Done || state == cpu_Crashed) {
          std::printf("  FAILED: %s stopped (state %d) at %.4f s\n", c.name.c_str(), state, now);
          ++failures;
          return std::nullopt;
        }
      }
    }
    if (!to_host.empty()) {
      if (out.base_first_byte_s < 0) out.base_first_byte_s = now;
      for (const auto& m : host.feed(to_host.data(), to_host.size(), now)) {
        if (m.creator == chips[0].id && out.base_attached_s < 0) out.base_attached_s = now;
        if (m.creator == chips[1].id) {
          if (out.child_attached_s < 0) {
            out.child_attached_s = now;
            out.child_parent_ok = m.parent == chips[0].id && m.port == 0;
          }
          if (m.kind == tangible::hw::MessageKind::kType) out.child_type_known = true;
        }
      }
      to_host.clear();
    }
    if (t >= next_poll) {
      host.tick(now);
      for (uint8_t b : poll)
        avr_raise_irq(avr_io_getirq(chips[0].avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT), b);
      next_poll += poll_every;
    }
  }
  out.base_pc = chips[0].avr->pc;
  if (with_child) out.child_pc = chips[1].avr->pc;
  for (int i = 0; i < n; ++i) avr_terminate(chips[i].avr);
  return out;
}

// A lone chip with the bootloader and a silent inlet: emulated seconds until its program counter first
// leaves the boot section (the bootloader gave up waiting and jumped to the application), or -1.
double bootloader_exit_s(elf_firmware_t& fw, const BootImage& boot, double max_s) {
  Chip c;
  c.name = "lone", c.id = 0x1D1A00B2u;
  if (!make_chip(c, fw, &boot)) return -1;
  const uint64_t end = static_cast<uint64_t>(max_s * kClockHz);
  double left = -1;
  while (c.avr->cycle < end) {
    const int state = avr_run(c.avr);
    if (state == cpu_Done || state == cpu_Crashed) break;
    if (c.avr->pc < boot.base) {
      left = static_cast<double>(c.avr->cycle) / kClockHz;
      break;
    }
  }
  avr_terminate(c.avr);
  return left;
}

void check_fuses(const elf_firmware_t& fw) {
  if (!fw.fuse || fw.fusesize < 3) {
    check(false, "the ELF carries its fuses (.fuse section, firmware/board/avr_mega2560/fuses.c)");
    return;
  }
  const uint8_t low = fw.fuse[0], high = fw.fuse[1], ext = fw.fuse[2];
  std::printf("  fuses in the ELF: low 0x%02X, high 0x%02X, extended 0x%02X\n", low, high, ext);
  check((high & 0x01) != 0, "BOOTRST unprogrammed: the chip resets to 0x0000, no bootloader runs");
  check((high & 0x20) == 0, "SPIEN programmed: the part stays flashable over ISP");
  check((high & 0x08) == 0, "EESAVE programmed: a chip erase keeps the part's id and type (EEPROM)");
  check((high & 0x40) != 0, "JTAGEN unprogrammed: PF4..PF7 are free");
  check((ext & 0x07) == 0x04, "BODLEVEL 100: brown-out reset at 4.3 V");
  check((low & 0x0F) == 0x0F && (low & 0x30) == 0x10 && (low & 0x80) != 0,
        "low-power crystal 8-16 MHz, SUT 01 (16K CK, no 65 ms delay), no clock divider");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PART.elf [--stk500v2 HEX [--expect-attach]]\n", argv[0]);
    return 2;
  }
  const char* boot_path = nullptr;
  bool expect_attach = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--stk500v2" && i + 1 < argc)
      boot_path = argv[++i];
    else if (a == "--expect-attach")
      expect_attach = true;
    else {
      std::fprintf(stderr, "unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  const auto wall0 = std::chrono::steady_clock::now();
  elf_firmware_t fw{};
  if (elf_read_firmware(argv[1], &fw) != 0) {
    std::printf("FAIL: cannot read %s\n", argv[1]);
    return 1;
  }
  std::optional<BootImage> boot;
  if (boot_path) {
    boot = read_boot_image(boot_path);
    if (!boot) {
      std::printf("FAIL: cannot read the bootloader image %s\n", boot_path);
      return 1;
    }
    std::printf("simavr boot test: %s with the bootloader %s (%zu bytes at 0x%05X, BOOTRST programmed)\n",
                argv[1], boot_path, boot->bytes.size(), boot->base);
    check(boot->base == kBootSectionByte && boot->bytes.size() <= 8192,
          "the bootloader sits in the 8 KB boot section at 0x3E000 (BOOTSZ 00)");
  } else {
    std::printf("simavr boot test: %s, no bootloader (ISP-flashed DIY part)\n", argv[1]);
    check_fuses(fw);
  }
  const BootImage* img = boot ? &*boot : nullptr;
  const bool positive = !boot || expect_attach;

  if (boot && !expect_attach) {
    const double left = bootloader_exit_s(fw, *boot, kBootTimeoutMaxS);
    check(left > 0, left > 0 ? fmt("control: with a silent inlet the bootloader starts the application after "
                                   "%.3f s",
                                   left)
                             : fmt("control: with a silent inlet the bootloader starts the application within "
                                   "%.0f s",
                                   kBootTimeoutMaxS));
  }

  if (positive) {
    // J powered at 0 s with the host polling from 1 ms; K plugged into the running J at kPlugS.
    const double run_s = kPlugS + 0.3;
    const std::optional<Outcome> o = run_device(fw, img, img, true, run_s);
    if (!o) {
      std::printf("simavr boot test: FAIL\n");
      return 1;
    }
    const double base_ms = o->base_attached_s * 1000.0;
    const double child_ms = (o->child_attached_s - kPlugS) * 1000.0;
    check(o->base_first_byte_s > 0 && o->base_first_byte_s * 1000.0 <= kBaseAttachMs,
          o->base_first_byte_s > 0
              ? fmt("J (base) answers the host's polls %.2f ms after power-on (polled from 1 ms)",
                    o->base_first_byte_s * 1000.0)
              : fmt("J (base) answers the host's polls: never in %.1f s", run_s));
    check(o->base_attached_s > 0 && base_ms <= kBaseAttachMs,
          o->base_attached_s > 0
              ? fmt("J attached at the host %.2f ms after power-on (stated: within %.0f ms)", base_ms, kBaseAttachMs)
              : fmt("J attached at the host within %.0f ms of power-on: never in %.1f s", kBaseAttachMs, run_s));
    check(o->child_attached_s > 0 && child_ms <= kChildAttachMs,
          o->child_attached_s > 0
              ? fmt("K, plugged into the polling J at %.1f s, attached %.2f ms after its power-on (stated: within "
                    "%.0f ms)",
                    kPlugS, child_ms, kChildAttachMs)
              : fmt("K, plugged into the polling J at %.1f s, attached within %.0f ms: never in %.1f s", kPlugS,
                    kChildAttachMs, run_s - kPlugS));
    check(o->child_parent_ok, "K's messages reach the host relayed by J, outlet 0");
    check(o->child_type_known, "K's TYPE reached the host");
  } else {
    // A: the device runs (J without a bootloader); K with stk500v2 is plugged in at kPlugS.
    const std::optional<Outcome> a = run_device(fw, nullptr, img, true, kPlugS + kHangS);
    // B: the base part with stk500v2, the host polling from 1 ms (opening the port resets the board).
    const std::optional<Outcome> b = run_device(fw, img, nullptr, false, kHangS);
    if (!a || !b) {
      std::printf("simavr boot test: FAIL\n");
      return 1;
    }
    char pcs[200];
    check(a->base_attached_s > 0, "A: the running J (no bootloader) is attached, so it polls its outlet");
    std::snprintf(pcs, sizeof pcs,
                  "A: K (stk500v2) plugged into the polling J at %.1f s is not attached after %.1f s, and is still "
                  "in its bootloader (pc 0x%05X)",
                  kPlugS, kHangS, static_cast<unsigned>(a->child_pc));
    check(a->child_attached_s < 0 && a->child_pc >= boot->base, pcs);
    std::snprintf(pcs, sizeof pcs,
                  "B: J (stk500v2) polled by the host from 1 ms is not attached after %.1f s, and is still in its "
                  "bootloader (pc 0x%05X)",
                  kHangS, static_cast<unsigned>(b->base_pc));
    check(b->base_attached_s < 0 && b->base_pc >= boot->base, pcs);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  std::printf("emulated in %.2f s wall\n", wall);
  std::printf("simavr boot test: %s\n", failures == 0 ? "PASS" : "FAIL");
  return failures == 0 ? 0 : 1;
}
