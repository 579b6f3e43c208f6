// Serial ports on real pseudo-terminals, and the reader thread: polling, publishing, reconnecting.
#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include "plan_fixtures.h"
#include "hw/device_simulator.h"
#include "hw/posix_serial_port.h"
#include "hw/pty.h"
#include "hw/serial_reader.h"
#include "hw/simulated_port.h"
#include "test_support.h"

using namespace tangible;
using namespace tangible::hw;
using namespace std::chrono_literals;

TEST_CASE("serial: bad paths are errors naming the path", "[hw][serial]") {
  auto r = open_serial_port("/dev/does-not-exist-tangible", kDeviceBaud);
  REQUIRE(!r.ok());
  CHECK(r.error().find("/dev/does-not-exist-tangible") != std::string::npos);
  const auto dir = test::scratch_dir("serial_bad");
  const auto file = dir / "plain.txt";
  {
    std::FILE* f = std::fopen(file.c_str(), "w");
    std::fclose(f);
  }
  auto p = PosixSerialPort::open(file.string(), kDeviceBaud);
  REQUIRE(!p.ok());
  CHECK(p.error().find("not a terminal") != std::string::npos);
  CHECK(list_serial_ports().ok());  // may be empty in a container; must not fail
}

TEST_CASE("serial: the port opens at the kit's link speed (a pty keeps it), a speed <= 0 is an error",
          "[hw][serial][baud]") {
  auto pty = Pty::open();
  REQUIRE(pty.ok());
  for (int bad : {0, -250000}) {
    auto r = open_serial_port(pty->slave_path(), bad);
    REQUIRE(!r.ok());
    CHECK(r.error() == pty->slave_path() + ": " + std::to_string(bad) + " baud: expected a positive speed");
  }
  if (pty->client_baud() < 0) TANGIBLE_SKIP("this system cannot read a pty's speed (no termios2)");
  CHECK(pty->client_baud() == kDeviceBaud);  // as Pty::open leaves it
  // 250000 (the DIY kit: no termios constant, set through termios2), then back to the paper's 230400.
  for (int baud : {250000, kDeviceBaud, 115200}) {
    auto port = open_serial_port(pty->slave_path(), baud);
    REQUIRE(port.ok());
    CHECK(pty->client_baud() == baud);
    const uint8_t byte = 0x5a;
    REQUIRE(pty->write(&byte, 1).ok());  // and the port works at that speed
    uint8_t got = 0;
    size_t n = 0;
    for (int i = 0; i < 50 && n == 0; ++i) {
      auto r = (*port)->read(&got, 1, 20);
      REQUIRE(r.ok());
      n = *r;
    }
    CHECK(n == 1);
    CHECK(got == byte);
  }
}

TEST_CASE("serial: bytes cross a pty both ways, raw (0x00, 0x0D, 0x11 intact), closing is seen",
          "[hw][serial]") {
  auto pty = Pty::open();
  REQUIRE(pty.ok());
  auto port = open_serial_port(pty->slave_path(), kDeviceBaud);
  REQUIRE(port.ok());
  std::vector<uint8_t> all(256);
  for (int i = 0; i < 256; ++i) all[i] = static_cast<uint8_t>(i);
  REQUIRE(pty->write(all.data(), all.size()).ok());
  std::vector<uint8_t> got;
  uint8_t buf[512];
  for (int i = 0; i < 100 && got.size() < 256; ++i) {
    auto r = (*port)->read(buf, sizeof buf, 20);
    REQUIRE(r.ok());
    got.insert(got.end(), buf, buf + *r);
  }
  CHECK(got == all);
  REQUIRE((*port)->write(all.data(), all.size()).ok());
  got.clear();
  for (int i = 0; i < 100 && got.size() < 256; ++i) {
    auto r = pty->read(buf, sizeof buf, 20);
    REQUIRE(r.ok());
    got.insert(got.end(), buf, buf + *r);
  }
  CHECK(got == all);  // no echo, no translation
  auto r = (*port)->read(buf, sizeof buf, 10);
  REQUIRE(r.ok());
  CHECK(*r == 0);                  // timeout
  { Pty gone = std::move(*pty); }  // the device vanishes
  bool failed = false;
  for (int i = 0; i < 10 && !failed; ++i) failed = !(*port)->read(buf, sizeof buf, 20).ok();
  CHECK(failed);
}

namespace {
// Serves a simulator on a pty in real time until `stop` (what `tangible simulate --pty` does).
void serve(Pty& pty, DeviceSimulator& sim, std::atomic<bool>& stop) {
  const auto t0 = std::chrono::steady_clock::now();
  const double base = sim.now();
  uint8_t buf[1024];
  while (!stop) {
    auto r = pty.read(buf, sizeof buf, 1);
    if (r.ok() && *r) sim.host_write(buf, *r);
    sim.advance_to(base + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    const auto out = sim.host_read();
    if (!out.empty()) (void)pty.write(out.data(), out.size());
  }
}
}  // namespace

TEST_CASE("serial reader: live state over a pty, and reconnect when the port vanishes",
          "[hw][serial][realtime]") {
  auto d = describe_device(test::ten_part_plan());
  REQUIRE(d.ok());
  DeviceSimulator sim(*d, Motion::random(*d, 3), FaultSpec{});
  const auto dir = test::scratch_dir("reader");
  const std::string link = (dir / "device").string();  // a stable name, like a udev symlink
  auto pty = Pty::open();
  REQUIRE(pty.ok());
  std::filesystem::create_symlink(pty->slave_path(), link);

  SerialReader reader([link] { return open_serial_port(link, kDeviceBaud); });
  reader.start();
  std::atomic<bool> stop{false};
  std::thread device([&] { serve(*pty, sim, stop); });
  auto wait_for = [&](auto pred, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      if (pred(*reader.latest())) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  };
  auto all_attached = [](const DeviceState& s) {
    int n = 0;
    for (const PartState& p : s.parts) n += p.attached && p.type_known;
    return s.connected && n == 10;
  };
  CHECK(wait_for(all_attached, 3.0));
  // Versions never go back; a state's angles are never newer than the state.
  uint64_t version = 0;
  for (int i = 0; i < 50; ++i) {
    auto s = reader.latest();
    CHECK(s->version >= version);
    version = s->version;
    for (const PartState& p : s->parts)
      if (p.has_angles) CHECK(p.data_time <= s->time);
    std::this_thread::sleep_for(2ms);
  }
  // The device vanishes: the reader notices, parts time out, then it reconnects to a new pty.
  stop = true;
  device.join();
  { Pty gone = std::move(*pty); }
  std::filesystem::remove(link);
  CHECK(wait_for([](const DeviceState& s) { return !s.connected; }, 2.0));
  // With the port gone the parts still time out (2 s), so that their return is a re-plug.
  CHECK(wait_for(
      [](const DeviceState& s) {
        for (const PartState& p : s.parts)
          if (p.attached) return false;
        return !s.parts.empty();
      },
      3.0));
  auto pty2 = Pty::open();
  REQUIRE(pty2.ok());
  std::filesystem::create_symlink(pty2->slave_path(), link);
  stop = false;
  std::thread device2([&] { serve(*pty2, sim, stop); });
  CHECK(wait_for(all_attached, 3.0));
  stop = true;
  device2.join();
  reader.stop();
  const ReaderStatus st = reader.status();
  CHECK(st.connects >= 2);
  CHECK(st.disconnects >= 1);
  bool replug = false;
  for (const TopologyEvent& e : reader.take_events())
    replug |= e.kind == TopologyEventKind::kAttached && e.replug;
  CHECK(replug);
}

TEST_CASE("simulated port: the simulator in-process behind the SerialPort interface",
          "[hw][serial][realtime]") {
  auto d = describe_device(test::ten_part_plan());
  REQUIRE(d.ok());
  auto sim = std::make_shared<DeviceSimulator>(*d, Motion::still(*d), FaultSpec{});
  SerialReader reader([sim]() -> Result<std::unique_ptr<SerialPort>> {
    return std::unique_ptr<SerialPort>(new SimulatedPort(sim));
  });
  reader.start();
  bool ok = false;
  for (int i = 0; i < 300 && !ok; ++i) {
    std::this_thread::sleep_for(10ms);
    auto s = reader.latest();
    int n = 0;
    for (const PartState& p : s->parts) n += p.attached;
    ok = n == 10;
  }
  reader.stop();
  CHECK(ok);
}
