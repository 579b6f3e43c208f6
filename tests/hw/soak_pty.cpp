// The "Done when" soak: a 10-part simulated device over a REAL pty (bytes written by the simulator to the
// master, read by the host through PosixSerialPort on the slave, polls the other way), with 1% corrupted
// and 1% dropped bytes on the host link and random subtree unplug/replug, for 120 simulated seconds.
// A simulated clock drives both sides in lock-step (5 ms per poll), so the run is deterministic and takes
// a few wall seconds.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <numbers>

#include "plan_fixtures.h"
#include "hw/device_simulator.h"
#include "hw/host_link.h"
#include "hw/pty.h"
#include "hw/serial_port.h"
#include "test_support.h"

using namespace tangible;
using namespace tangible::hw;

namespace {

// Reads exactly n bytes from the port (they are in flight through the pty), failing after 2 s.
std::vector<uint8_t> read_exactly(SerialPort& port, size_t n) {
  std::vector<uint8_t> out(n);
  size_t got = 0;
  for (int tries = 0; got < n && tries < 200; ++tries) {
    auto r = port.read(out.data() + got, n - got, 10);
    REQUIRE(r.ok());
    got += *r;
  }
  REQUIRE(got == n);
  return out;
}

std::vector<uint8_t> read_master_exactly(Pty& pty, size_t n) {
  std::vector<uint8_t> out(n);
  size_t got = 0;
  for (int tries = 0; got < n && tries < 200; ++tries) {
    auto r = pty.read(out.data() + got, n - got, 10);
    REQUIRE(r.ok());
    got += *r;
  }
  REQUIRE(got == n);
  return out;
}

// Differences between the host's attached tree and the simulator's connected parts ("" if none).
std::string topology_diff(const HostLink& host, const DeviceSimulator& sim) {
  std::ostringstream o;
  const DeviceDescription& d = sim.device();
  const auto& parts = host.topology().parts();
  for (int i = 0; i < static_cast<int>(d.parts.size()); ++i) {
    auto it = parts.find(d.parts[i].id);
    const bool attached = it != parts.end() && it->second.attached;
    if (attached != sim.connected(i)) {
      o << d.parts[i].label
        << (attached ? " attached on host but not connected; " : " connected but not attached; ");
      continue;
    }
    if (!attached) continue;
    const TrackedPart& t = it->second;
    const uint32_t parent = d.parts[i].parent < 0 ? 0u : d.parts[d.parts[i].parent].id;
    const uint8_t port = d.parts[i].parent < 0 ? TG_PORT_EMPTY : static_cast<uint8_t>(d.parts[i].port);
    if (t.parent != parent || t.port != port) o << d.parts[i].label << " wrong parent/port; ";
    const uint8_t kind = d.parts[i].kind == PartKind::kJoint ? TG_PART_JOINT : TG_PART_SPLITTER;
    if (!t.type_known || t.type.part_kind != kind) o << d.parts[i].label << " type unknown or wrong; ";
  }
  for (const auto& [id, t] : parts)
    if (d.index_of(id) < 0) o << "unknown part " << id << " on host; ";
  return o.str();
}

}  // namespace

TEST_CASE("soak: 10-part device over a real pty, 1% corrupt + 1% drop, random unplug/replug", "[hw][soak]") {
  const Plan plan = test::ten_part_plan();
  auto device = describe_device(plan);
  REQUIRE(device.ok());
  REQUIRE(device->parts.size() == 10);
  const Motion motion = Motion::random(*device, 5, 1.0, 1.3, 200.0);
  FaultSpec faults;
  faults.corrupt = 0.01;
  faults.drop = 0.01;
  faults.unplug_every = 3.0;
  faults.unplug_min = 0.3;
  faults.unplug_max = 4.0;
  faults.seed = 20161;
  DeviceSimulator sim(*device, motion, faults);

  auto pty = Pty::open();
  REQUIRE(pty.ok());
  auto opened = open_serial_port(pty->slave_path(), kDeviceBaud);
  REQUIRE(opened.ok());
  SerialPort& port = **opened;

  HostLink host;
  const std::vector<uint8_t> poll = HostLink::poll_frame();
  const DeviceDescription& d = sim.device();
  const double seconds = 120.0, dt = 0.005;

  uint64_t accepted = 0, data_checked = 0, forged = 0, wrong_link = 0, wrong_angles = 0;
  std::map<uint32_t, double> last_heard;  // by the test's own bookkeeping
  std::vector<TopologyEvent> detaches;
  std::vector<double> detach_errors;
  int false_detaches = 0, replug_checks = 0, replug_failures = 0, quiet_checks = 0, quiet_failures = 0;
  std::vector<double> ages;  // age of the published angles when no fault is active
  std::string first_failure;
  std::set<size_t> replug_done;

  for (int step = 1; step * dt <= seconds + 1e-9; ++step) {
    const double t = step * dt;
    // Host -> pty -> simulator.
    REQUIRE(port.write(poll.data(), poll.size()).ok());
    const std::vector<uint8_t> down = read_master_exactly(*pty, poll.size());
    sim.host_write(down.data(), down.size());
    sim.advance_to(t);
    // Simulator -> pty -> host.
    const std::vector<uint8_t> up = sim.host_read();
    if (!up.empty()) REQUIRE(pty->write(up.data(), up.size()).ok());
    const std::vector<uint8_t> got = read_exactly(port, up.size());
    for (const Message& m : host.feed(got.data(), got.size(), t)) {
      ++accepted;
      const int i = d.index_of(m.creator);
      if (i < 0 || !sim.created(m.bytes.data(), m.length - 7u)) {
        ++forged;
        continue;
      }
      const uint32_t parent = d.parts[i].parent < 0 ? 0u : d.parts[d.parts[i].parent].id;
      const uint8_t pport = d.parts[i].parent < 0 ? TG_PORT_EMPTY : static_cast<uint8_t>(d.parts[i].port);
      if (m.parent != parent || m.port != pport) ++wrong_link;
      last_heard[m.creator] = t;
      if (m.parent) last_heard[m.parent] = t;
      if (m.kind == MessageKind::kData) {
        ++data_checked;
        bool match = false;
        // A recovered sample (its own message lost) has its carrier's seq: its truth is by sample number.
        // Version 3 sends it as differences scaled by 2^shift: within half that step of what was read.
        const int shift = m.recovered ? m.bytes[TG_HEADER_SIZE + 10] >> 6 : 0;
        const int tolerance = shift > 0 ? 1 << (shift - 1) : 0;
        for (const DataTruth& truth :
             m.recovered ? sim.sample_truth(m.creator, m.sample) : sim.data_truth(m.creator, m.seq)) {
          bool all = true;
          for (int a = 0; a < 4; ++a) {
            const int off = (truth.raw[a] - m.raw_angles[a] + 16384) % 16384;
            all = all && std::min(off, 16384 - off) <= tolerance;
          }
          for (int a = 0; a < 4; ++a)
            all = all && std::abs(wrap_angle(raw_to_radians(m.raw_angles[a]) - truth.sensor[a])) <=
                             (0.5 + tolerance) * 2 * std::numbers::pi / 16384 + 1e-9;
          match |= all;
        }
        wrong_angles += !match;
      }
    }
    host.tick(t);
    for (const TopologyEvent& e : host.take_events()) {
      if (e.kind != TopologyEventKind::kDetached) continue;
      detaches.push_back(e);
      detach_errors.push_back(e.time - (last_heard[e.id] + kDetachSeconds));
      // A detach must follow a real disconnection of the part (a fault on it or an ancestor).
      const int i = d.index_of(e.id);
      bool real = false;
      for (const FaultEvent& f : sim.faults())
        for (int a = i; a >= 0 && !real; a = d.parts[a].parent)
          real |= a == f.part && f.start <= e.time && f.end >= last_heard[e.id] - 0.05;
      false_detaches += !real;
    }
    // Is a fault active now, or recent enough that the host cannot know yet?
    bool quiet = t >= 0.5;  // the boot at t = 0 is like a replug
    for (const FaultEvent& f : sim.faults()) quiet = quiet && !(f.start <= t + 1e-9 && t < f.end + 0.5);
    // Topology right again 0.5 s after each replug.
    for (size_t k = 0; k < sim.faults().size(); ++k) {
      const FaultEvent& f = sim.faults()[k];
      if (replug_done.count(k) || t < f.end + 0.5) continue;
      replug_done.insert(k);
      bool other = false;
      for (const FaultEvent& g : sim.faults()) other |= &g != &f && g.start <= t && g.end > f.end - 1e-9;
      if (other) continue;  // another subtree is out now
      ++replug_checks;
      const std::string diff = topology_diff(host, sim);
      if (!diff.empty()) {
        ++replug_failures;
        if (first_failure.empty()) first_failure = "t=" + std::to_string(t) + " after replug: " + diff;
      }
    }
    if (quiet) {
      ++quiet_checks;
      const std::string diff = topology_diff(host, sim);
      if (!diff.empty()) {
        ++quiet_failures;
        if (first_failure.empty()) first_failure = "t=" + std::to_string(t) + " quiet: " + diff;
      }
      if (step % 20 == 0) {
        const DeviceState s = host.snapshot(t);
        for (const PartState& p : s.parts) {
          if (!p.has_angles || !p.attached) continue;
          ages.push_back(t - p.data_time);
          bool match = false;
          for (const DataTruth& truth : sim.data_truth(p.id, p.data_seq)) match |= truth.raw == p.raw_angles;
          wrong_angles += !match;
        }
      }
    }
  }

  std::sort(ages.begin(), ages.end());
  std::sort(detach_errors.begin(), detach_errors.end());
  const DecoderTotals& tot = host.decoder().totals();
  int unplugs_long = 0, missing_detaches = 0;
  for (const FaultEvent& f : sim.faults()) {
    if (f.end - f.start < kDetachSeconds + 0.2 || f.start + kDetachSeconds + 0.2 > seconds) continue;
    ++unplugs_long;
    for (int i = 0; i < static_cast<int>(d.parts.size()); ++i) {
      bool inside = false;
      for (int a = i; a >= 0; a = d.parts[a].parent) inside |= a == f.part;
      if (!inside) continue;
      bool seen = false;
      for (const TopologyEvent& e : detaches)
        seen |= e.id == d.parts[i].id && e.time >= f.start && e.time <= f.end + 0.1;
      missing_detaches += !seen;
    }
  }
  std::ostringstream report;
  report << "simulated " << seconds << " s; link: " << sim.link_stats().bytes_to_host << " bytes up, "
         << sim.link_stats().corrupted << " corrupted, " << sim.link_stats().dropped << " dropped; frames "
         << tot.frames << ", accepted " << tot.accepted << ", rejected " << tot.rejected() << " (crc "
         << tot.crc_errors << ", link crc " << tot.link_crc_errors << ", length " << tot.length_errors
         << ", cobs " << tot.cobs_errors << ", other " << tot.version_errors + tot.kind_errors + tot.oversize
         << ")\n"
         << "faults " << sim.faults().size() << " (unplugs > 2.2 s: " << unplugs_long << "), detach events "
         << detaches.size() << ", detach timing error min/max "
         << (detach_errors.empty() ? 0 : detach_errors.front()) << "/"
         << (detach_errors.empty() ? 0 : detach_errors.back()) << " s; replug checks " << replug_checks
         << " (failed " << replug_failures << "), quiet checks " << quiet_checks << " (failed "
         << quiet_failures << "); published angle age median " << (ages.empty() ? 0 : ages[ages.size() / 2])
         << " s, max " << (ages.empty() ? 0 : ages.back()) << " s";
  WARN(report.str());
  if (!first_failure.empty()) WARN("first topology failure: " << first_failure);

  CHECK(accepted > 20000);
  CHECK(tot.rejected() > 1000);  // the faults really hit
  CHECK(forged == 0);            // no corrupted message ever accepted
  CHECK(wrong_link == 0);
  CHECK(wrong_angles == 0);
  CHECK(data_checked > 10000);
  CHECK(unplugs_long >= 5);
  CHECK(missing_detaches == 0);
  CHECK(false_detaches == 0);
  REQUIRE(!detach_errors.empty());
  CHECK(detach_errors.front() >= -0.1);
  CHECK(detach_errors.back() <= 0.1);
  CHECK(replug_checks >= 10);
  CHECK(replug_failures == 0);
  CHECK(quiet_failures == 0);
  REQUIRE(!ages.empty());
  CHECK(ages[ages.size() / 2] < 0.05);
}
