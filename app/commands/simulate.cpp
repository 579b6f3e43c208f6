// `tangible simulate --plan PLAN.json [--pty] [--motion samples|random|still|file] [--motion-file F]
//                    [--faults SPEC] [--seconds S] [--link PATH]`
// Builds the device the plan prescribes from host-board firmware instances, moves it and injects faults
// (hw/fault_spec.h for SPEC). With --pty it serves the device on a pseudo-terminal, prints its path
// ("pty: /dev/pts/N") and runs in real time for S seconds (0: until killed); --link also makes a stable
// symlink to the pty. Without --pty it runs in-process with the host's reader attached and prints what
// the host saw, like `tangible monitor`.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "app/command.h"
#include "hw/device_description.h"
#include "hw/device_simulator.h"
#include "hw/fault_spec.h"
#include "hw/motion.h"
#include "hw/pty.h"
#include "hw/serial_reader.h"
#include "hw/simulated_port.h"
#include "io/motion_file.h"
#include "io/plan_json.h"

namespace tangible::app {

std::string format_device_state(const hw::DeviceState& s, const std::vector<hw::TopologyEvent>& events,
                                bool json);

namespace {

struct SimulateOptions {
  std::string plan, motion = "samples", motion_file, faults, link;
  bool pty = false, json = false;
  double seconds = -1;  // default: 5 s in-process, forever on a pty
  uint64_t seed = 1;
};

int fail_simulate(const std::string& message) {
  std::fprintf(stderr, "simulate: %s\n", message.c_str());
  return 1;
}

int run_simulate(const SimulateOptions& opt) {
  auto plan = io::read_plan(opt.plan);
  if (!plan) return fail_simulate(plan.error());
  auto device = hw::describe_device(*plan);
  if (!device) return fail_simulate(opt.plan + ": " + device.error());
  auto faults = hw::parse_fault_spec(opt.faults);
  if (!faults) return fail_simulate(faults.error());
  Result<hw::Motion> motion = hw::Motion::still(*device);
  if (opt.motion == "samples")
    motion = hw::Motion::from_samples(*plan, *device);
  else if (opt.motion == "random")
    motion = hw::Motion::random(*device, opt.seed);
  else if (opt.motion == "file")
  {
    auto keys = io::read_motion_file(opt.motion_file, device->joint_count());
    motion = keys.ok() ? hw::Motion::from_keys(*device, *keys) : Result<hw::Motion>(Error{keys.error()});
  }
  else if (opt.motion != "still")
    return fail_simulate("--motion must be samples, random, still or file");
  if (!motion) return fail_simulate(motion.error());
  auto sim = std::make_shared<hw::DeviceSimulator>(*device, std::move(motion).value(), *faults);

  if (!opt.pty) {
    const double seconds = opt.seconds < 0 ? 5.0 : opt.seconds;
    hw::SerialReader reader([sim]() -> Result<std::unique_ptr<hw::SerialPort>> {
      return std::unique_ptr<hw::SerialPort>(new hw::SimulatedPort(sim));
    });
    reader.start();
    std::vector<hw::TopologyEvent> events;
    const auto t_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < t_end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      for (const auto& e : reader.take_events()) events.push_back(e);
    }
    reader.stop();
    std::fputs(format_device_state(*reader.latest(), events, opt.json).c_str(), stdout);
    return 0;
  }

  auto pty = hw::Pty::open();
  if (!pty) return fail_simulate(pty.error());
  if (!opt.link.empty()) {
    std::error_code ec;
    std::filesystem::remove(opt.link, ec);
    std::filesystem::create_symlink(pty->slave_path(), opt.link, ec);
    if (ec) return fail_simulate(opt.link + ": cannot link to " + pty->slave_path() + ": " + ec.message());
  }
  std::printf("pty: %s\n", pty->slave_path().c_str());
  std::printf("device: %zu parts (%d joints); faults: %s\n", device->parts.size(), device->joint_count(),
              hw::to_string(*faults).c_str());
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  uint8_t buf[1024];
  for (;;) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (opt.seconds > 0 && t >= opt.seconds) break;
    auto r = pty->read(buf, sizeof buf, 1);
    if (!r) return fail_simulate(r.error());
    if (*r) sim->host_write(buf, *r);
    sim->advance_to(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    const std::vector<uint8_t> out = sim->host_read();
    if (!out.empty())
      if (auto w = pty->write(out.data(), out.size()); !w)
        std::fprintf(stderr, "simulate: %s\n", w.error().c_str());
  }
  const hw::LinkStats& ls = sim->link_stats();
  std::printf(
      "simulated %.1f s: %llu bytes to the host, %llu from it, %llu corrupted, %llu dropped, %zu faults\n",
      sim->now(), static_cast<unsigned long long>(ls.bytes_to_host),
      static_cast<unsigned long long>(ls.bytes_from_host), static_cast<unsigned long long>(ls.corrupted),
      static_cast<unsigned long long>(ls.dropped), sim->faults().size());
  if (!opt.link.empty()) ::unlink(opt.link.c_str());
  return 0;
}

RegisterCommand register_simulate{
    {"simulate", "Simulate the device a plan prescribes (on a pty, or in-process)",
     [](CLI::App& cmd) -> Runner {
       auto opts = std::make_shared<SimulateOptions>();
       cmd.add_option("--plan", opts->plan, "Plan file (.plan.json) from `tangible reduce`")->required();
       cmd.add_flag("--pty", opts->pty, "Serve the device on a pseudo-terminal (prints its path)");
       cmd.add_option("--motion", opts->motion, "samples (default), random, still or file");
       cmd.add_option("--motion-file", opts->motion_file, "Angles file for --motion file (hw/motion.h)");
       cmd.add_option("--faults", opts->faults,
                      "e.g. corrupt=1%,drop=1%,unplug=3,power=10,links=host,seed=7");
       cmd.add_option("--seconds", opts->seconds, "Run time (default: 5 in-process, forever on a pty)");
       cmd.add_option("--link", opts->link, "With --pty: also make this symlink to the pty");
       cmd.add_option("--seed", opts->seed, "Seed of --motion random");
       cmd.add_flag("--json", opts->json, "In-process: print the result as JSON");
       return [opts] { return run_simulate(*opts); };
     }}};

}  // namespace
}  // namespace tangible::app
