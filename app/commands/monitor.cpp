// `tangible monitor PORT [--kit KIT | --plan PLAN] [--seconds S] [--json]` (or `--list`): connects to a
// device as the host does, at the link speed of its kit (Kit::link_baud: 250000 for assets/kits/diy.json,
// the paper's 230400 without --kit/--plan)
// (polls every 5 ms, reconnects when the port vanishes) and prints the topology (parts, types, parents,
// ports), the per-part message rates (data/type/child per second) and counters (received, CRC errors,
// lost, restarts, last seen). It is how a user checks a real device, and how the simulator is checked
// from outside. Exit status 1 when the port never opened.
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <numbers>

#include "app/command.h"
#include "core/device/kit.h"
#include "hw/serial_port.h"
#include "hw/serial_reader.h"
#include "io/kit_json.h"
#include "io/plan_json.h"

namespace tangible::app {

// Also used by `tangible simulate` (in-process mode).
std::string format_device_state(const hw::DeviceState& s, const std::vector<hw::TopologyEvent>& events,
                                bool json);

namespace {

struct MonitorOptions {
  std::string port;
  std::string kit, plan;  // whose link speed the port opens at (at most one)
  double seconds = 3.0;
  bool json = false;
  bool list = false;
};

std::string hex_id(uint32_t id) {
  char b[16];
  std::snprintf(b, sizeof b, "%08x", id);
  return b;
}

std::string kind_name(const hw::PartState& p) {
  if (!p.type_known) return "?";
  if (p.type.part_kind == TG_PART_JOINT) return "joint";
  return "splitter/" + std::to_string(p.type.subtype);
}

}  // namespace

std::string format_device_state(const hw::DeviceState& s, const std::vector<hw::TopologyEvent>& events,
                                bool json) {
  if (json) {
    nlohmann::json j;
    j["port"] = s.port;
    j["connected"] = s.connected;
    j["time"] = s.time;
    nlohmann::json parts = nlohmann::json::array();
    for (const hw::PartState& p : s.parts) {
      nlohmann::json q;
      q["id"] = hex_id(p.id);
      q["attached"] = p.attached;
      q["kind"] = !p.type_known ? "unknown" : p.type.part_kind == TG_PART_JOINT ? "joint" : "splitter";
      if (p.type_known) {
        q["subtype"] = p.type.part_kind == TG_PART_JOINT ? -1 : p.type.subtype;
        q["colour"] = {p.type.colour[0], p.type.colour[1], p.type.colour[2]};
        q["firmware"] = std::to_string(p.type.fw_major) + "." + std::to_string(p.type.fw_minor);
        q["outlets"] = p.type.outlets;
      }
      q["parent"] = p.parent ? hex_id(p.parent) : "host";
      q["port"] = p.port == TG_PORT_EMPTY ? -1 : p.port;
      if (p.has_angles) {
        nlohmann::json a = nlohmann::json::array();
        for (double x : p.angles) a.push_back(x * 180.0 / std::numbers::pi);
        q["angles_deg"] = a;
      }
      q["rates"] = {{"data", p.data_rate}, {"type", p.type_rate}, {"child", p.child_rate}};
      q["counters"] = {{"received", p.counters.received},
                       {"crc_errors", p.counters.crc_errors},
                       {"lost", p.counters.lost},
                       {"restarts", p.counters.restarts},
                       {"protocol_version", p.counters.version},
                       {"samples", p.counters.samples},
                       {"samples_recovered", p.counters.samples_recovered},
                       {"samples_lost", p.counters.samples_lost},
                       {"longest_gap_ms", 1000.0 * p.counters.longest_data_gap},
                       {"gaps_over_100ms", p.counters.data_gaps}};
      q["last_seen_age"] = p.last_heard < 0 ? -1.0 : s.time - p.last_heard;
      q["attach_count"] = p.attach_count;
      parts.push_back(q);
    }
    j["parts"] = parts;
    const hw::DecoderTotals& t = s.totals;
    j["totals"] = {{"bytes", t.bytes},
                   {"frames", t.frames},
                   {"accepted", t.accepted},
                   {"rejected", t.rejected()},
                   {"crc_errors", t.crc_errors},
                   {"link_crc_errors", t.link_crc_errors},
                   {"cobs_errors", t.cobs_errors},
                   {"length_errors", t.length_errors},
                   {"repaired", t.repaired},
                   {"split", t.split},
                   {"version1", t.version1},
                   {"samples_recovered", t.recovered}};
    nlohmann::json ev = nlohmann::json::array();
    for (const hw::TopologyEvent& e : events)
      ev.push_back(
          {{"time", e.time}, {"event", hw::to_string(e.kind)}, {"id", hex_id(e.id)}, {"replug", e.replug}});
    j["events"] = ev;
    return j.dump(2) + "\n";
  }
  std::string o;
  char line[512];
  std::snprintf(line, sizeof line, "%s: %s, %zu parts known\n", s.port.c_str(),
                s.connected ? "connected" : "not connected", s.parts.size());
  o += line;
  o += "  id        kind        parent    port attached  data/s type/s child/s  recv   crc  lost rst  "
       "seen(s)  angles(deg)\n";
  for (const hw::PartState& p : s.parts) {
    std::string angles;
    if (p.has_angles)
      for (double x : p.angles) {
        char a[16];
        std::snprintf(a, sizeof a, " %7.2f", x * 180.0 / std::numbers::pi);
        angles += a;
      }
    std::snprintf(line, sizeof line,
                  "  %s  %-10s  %-8s  %4d %-8s  %6.1f %6.1f %7.1f %5llu %5llu %5llu %3llu  %7.3f %s\n",
                  hex_id(p.id).c_str(), kind_name(p).c_str(), p.parent ? hex_id(p.parent).c_str() : "host",
                  p.port == TG_PORT_EMPTY ? -1 : p.port, p.attached ? "yes" : "no", p.data_rate, p.type_rate,
                  p.child_rate, static_cast<unsigned long long>(p.counters.received),
                  static_cast<unsigned long long>(p.counters.crc_errors),
                  static_cast<unsigned long long>(p.counters.lost),
                  static_cast<unsigned long long>(p.counters.restarts),
                  p.last_heard < 0 ? -1.0 : s.time - p.last_heard, angles.c_str());
    o += line;
    if (p.counters.data > 0) {  // the decoder's sample figures (recovered from the next message, lost)
      std::snprintf(line, sizeof line,
                    "            protocol v%u: %llu samples, %llu recovered, %llu lost; longest gap %.0f ms, %llu "
                    "over 100 ms\n",
                    static_cast<unsigned>(p.counters.version), static_cast<unsigned long long>(p.counters.samples),
                    static_cast<unsigned long long>(p.counters.samples_recovered),
                    static_cast<unsigned long long>(p.counters.samples_lost), 1000.0 * p.counters.longest_data_gap,
                    static_cast<unsigned long long>(p.counters.data_gaps));
      o += line;
    }
  }
  const hw::DecoderTotals& t = s.totals;
  std::snprintf(
      line, sizeof line,
      "  link: %llu bytes, %llu frames, %llu accepted, %llu rejected (crc %llu, link crc %llu, cobs %llu, "
      "length %llu); %llu repaired by the parity, %llu split from frames run together, %llu samples "
      "recovered, %llu version-1 messages\n",
      static_cast<unsigned long long>(t.bytes), static_cast<unsigned long long>(t.frames),
      static_cast<unsigned long long>(t.accepted), static_cast<unsigned long long>(t.rejected()),
      static_cast<unsigned long long>(t.crc_errors), static_cast<unsigned long long>(t.link_crc_errors),
      static_cast<unsigned long long>(t.cobs_errors), static_cast<unsigned long long>(t.length_errors),
      static_cast<unsigned long long>(t.repaired), static_cast<unsigned long long>(t.split),
      static_cast<unsigned long long>(t.recovered),
      static_cast<unsigned long long>(t.version1));
  o += line;
  return o;
}

namespace {

int run_monitor(const MonitorOptions& opt) {
  if (opt.list) {
    auto ports = hw::list_serial_ports();
    if (!ports) {
      std::fprintf(stderr, "%s\n", ports.error().c_str());
      return 1;
    }
    for (const hw::PortInfo& p : *ports) std::printf("%s\t%s\n", p.path.c_str(), p.description.c_str());
    return 0;
  }
  if (opt.port.empty()) {
    std::fprintf(stderr, "monitor: give a PORT (or --list)\n");
    return 2;
  }
  int baud = kPaperLinkBaud;
  if (!opt.kit.empty() && !opt.plan.empty()) {
    std::fprintf(stderr, "monitor: give --kit or --plan, not both\n");
    return 2;
  }
  if (!opt.kit.empty()) {
    Result<Kit> kit = io::read_kit(opt.kit);
    if (!kit) {
      std::fprintf(stderr, "monitor: %s\n", kit.error().c_str());
      return 1;
    }
    baud = kit->link_baud;
  } else if (!opt.plan.empty()) {
    Result<Plan> plan = io::read_plan(opt.plan);
    if (!plan) {
      std::fprintf(stderr, "monitor: %s\n", plan.error().c_str());
      return 1;
    }
    baud = plan->kit.link_baud;
  }
  const std::string path = opt.port;
  if (!opt.json) std::printf("%s at %d baud\n", path.c_str(), baud);
  hw::SerialReader reader([path, baud] { return hw::open_serial_port(path, baud); });
  reader.start();
  std::vector<hw::TopologyEvent> events;
  const auto t_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(opt.seconds);
  while (std::chrono::steady_clock::now() < t_end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (const hw::TopologyEvent& e : reader.take_events()) {
      if (!opt.json)
        std::printf("%8.3f  %-12s %s%s\n", e.time, hw::to_string(e.kind), hex_id(e.id).c_str(),
                    e.replug ? " (re-plugged)" : "");
      events.push_back(e);
    }
  }
  reader.stop();
  const hw::ReaderStatus st = reader.status();
  if (st.connects == 0) {
    std::fprintf(stderr, "monitor: %s\n", st.last_error.c_str());
    return 1;
  }
  std::fputs(format_device_state(*reader.latest(), events, opt.json).c_str(), stdout);
  return 0;
}

RegisterCommand register_monitor{
    {"monitor", "Connect to a device (or the simulator's pty) and print its topology, rates and counters",
     [](CLI::App& cmd) -> Runner {
       auto opts = std::make_shared<MonitorOptions>();
       cmd.add_option("port", opts->port, "Serial port or pty path (e.g. /dev/ttyUSB0, /dev/pts/3)");
       cmd.add_option("--kit", opts->kit, "Kit file: open the port at its link.baud (default: the paper's 230400)");
       cmd.add_option("--plan", opts->plan, "Plan file: open the port at its kit's link.baud");
       cmd.add_option("--seconds", opts->seconds, "How long to listen (default 3)");
       cmd.add_flag("--json", opts->json, "Print the result as JSON");
       cmd.add_flag("--list", opts->list, "List the serial ports and exit");
       return [opts] { return run_monitor(*opts); };
     }}};

}  // namespace
}  // namespace tangible::app
