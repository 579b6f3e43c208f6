#include "app/live_session.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/live/live_pose.h"
#include "core/live/recorder.h"
#include "hw/device_description.h"
#include "hw/device_simulator.h"
#include "hw/fault_spec.h"
#include "hw/host_link.h"
#include "hw/motion.h"
#include "io/gltf_animation_export.h"
#include "io/gltf_import.h"
#include "io/plan_json.h"
#include "io/take_journal.h"

namespace tangible::app {

std::vector<PhysicalPart> physical_parts(const hw::DeviceState& state) {
  std::vector<PhysicalPart> out;
  for (const hw::PartState& p : state.parts) {
    if (!p.attached) continue;
    PhysicalPart q;
    q.id = p.id;
    q.type_known = p.type_known;
    q.kind = p.type.part_kind == TG_PART_SPLITTER ? PartKind::kSplitter : PartKind::kJoint;
    q.splitter_type = p.type.subtype == TG_SUBTYPE_NONE ? -1 : p.type.subtype;
    q.parent = p.parent;
    q.port = p.port == TG_PORT_EMPTY ? 0 : p.port;
    out.push_back(q);
  }
  return out;
}

int device_angles(const hw::DeviceState& state, const DeviceBinding& binding, const Plan& plan,
                  const DeviceCalibration& calibration, std::vector<JointAngles>& out) {
  out.resize(plan.parts.size());
  int known = 0;
  for (size_t i = 0; i < plan.parts.size(); ++i) {
    if (plan.parts[i].kind != PartKind::kJoint || i >= binding.part_ids.size()) continue;
    const hw::PartState* p = state.find(binding.part_ids[i]);
    if (!p || !p->has_angles) continue;  // keeps the last angles in `out`
    out[i] = calibrated_angles(calibration, p->id, p->angles);
    ++known;
  }
  return known;
}

namespace {

constexpr double kPollPeriod = 0.005;    // seconds: the host polls the device every 5 ms
constexpr double kJournalPeriod = 0.25;  // seconds of take (and, in real time, of wall clock)
constexpr double kBindTimeout = 10.0;    // simulated seconds

Result<RecordingResult> export_takes(const Rig& rig, const Recorder& recorder, const std::string& out_path,
                                     double tolerance, RecordingResult result) {
  io::AnimationExportOptions opt;
  opt.reduction_tolerance_degrees = tolerance;
  auto rep = io::export_gltf_with_takes(rig, recorder.takes(), out_path, opt);
  if (!rep.ok()) return Error{rep.error()};
  result.out_path = out_path;
  result.keys_written = static_cast<int>(rep->keys_written);
  result.reduction_error_degrees = rep->max_rotation_error_degrees;
  return result;
}

}  // namespace

Result<RecordingResult> record_simulated_session(const SimulatedRecording& req) {
  auto rig = io::import_gltf(req.rig_path);
  if (!rig.ok()) return Error{rig.error()};
  auto plan = io::read_plan(req.plan_path);
  if (!plan.ok()) return Error{plan.error()};
  auto live = LivePose::create(*rig, *plan, req.method);
  if (!live.ok()) return Error{req.plan_path + ": does not fit " + req.rig_path + ": " + live.error()};
  auto device = hw::describe_device(*plan);
  if (!device.ok()) return Error{req.plan_path + ": " + device.error()};
  auto faults = hw::parse_fault_spec(req.faults);
  if (!faults.ok()) return Error{faults.error()};
  Result<hw::Motion> motion = Error{"--motion must be samples, random or file"};
  if (req.motion == "samples")
    motion = hw::Motion::from_samples(*plan, *device, req.seconds_per_sample);
  else if (req.motion == "random")
    motion = hw::Motion::random(*device, 1);
  else if (req.motion == "file")
    motion = hw::Motion::from_file(req.motion_file, *device);
  if (!motion.ok()) return Error{motion.error()};
  const double loop = motion->duration();
  hw::DeviceSimulator sim(*device, std::move(motion).value(), *faults);
  hw::HostLink link;
  const std::vector<uint8_t> poll = hw::HostLink::poll_frame();

  RecordingResult result;
  result.journal_path = req.journal.empty() ? req.out_path + ".journal" : req.journal;
  Recorder recorder = Recorder::for_skeleton(rig->skeleton);
  recorder.min_interval = 0.5 * kDeviceFramePeriod;
  auto journal =
      io::TakeJournalWriter::create(result.journal_path, recorder.joint_count(), recorder.root_count());
  if (!journal.ok()) return Error{journal.error()};

  const auto wall0 = std::chrono::steady_clock::now();
  double t = 0;
  auto step = [&] {  // one poll period of the simulated device and the host
    sim.host_write(poll.data(), poll.size());
    t += kPollPeriod;
    sim.advance_to(t);
    const std::vector<uint8_t> bytes = sim.host_read();
    link.feed(bytes.data(), bytes.size(), t);
    link.tick(t);
    if (req.realtime) std::this_thread::sleep_until(wall0 + std::chrono::duration<double>(t));
  };

  // Bind: wait until the topology matches the plan.
  DeviceBinding binding;
  while (!binding.bound) {
    for (int k = 0; k < 4; ++k) step();
    binding = bind_device(*plan, physical_parts(link.snapshot(t)));
    if (t > kBindTimeout) {
      std::string why = req.plan_path + ": the device did not bind within 10 s:";
      for (const std::string& d : binding.differences) why += "\n  " + d;
      return Error{why};
    }
  }
  result.bind_seconds = t;
  // The simulated device is exact: identity calibration. (The GUI's Calibrate button fills this in.)
  const DeviceCalibration calibration;

  // Start on a sample boundary so that sample poses fall on known take times.
  const double period = req.motion == "samples" ? req.seconds_per_sample : kDeviceFramePeriod;
  const double t0 = std::ceil((t + 0.1) / period - 1e-9) * period;
  while (t < t0 - 1e-9) step();
  const double length = req.seconds > 0 ? req.seconds : loop;
  auto take = recorder.begin_take(req.take_name, TakeMode::kContinuous);
  if (!take.ok()) return Error{take.error()};
  std::vector<JointAngles> angles(plan->parts.size());
  double last_flush = 0;
  int polls = 0;
  for (;;) {
    const double take_time = t - t0;
    if (polls % 4 == 0) {
      const hw::DeviceState state = link.snapshot(t);
      device_angles(state, binding, *plan, calibration, angles);
      live->update_from_angles(angles);
      if (Status s = recorder.add_key(std::round(take_time / kDeviceFramePeriod) * kDeviceFramePeriod, live->pose(),
                                      live->roots());
          !s)
        return Error{s.error()};
      if (take_time - last_flush >= kJournalPeriod - 1e-9) {
        if (Status s = journal->append(recorder.drain_events()); !s) return Error{s.error()};
        last_flush = take_time;
        if (req.on_journal_flush) req.on_journal_flush(take_time);
      }
    }
    if (take_time >= length - 1e-9) break;
    step();
    ++polls;
  }
  recorder.end_take();
  if (Status s = journal->append(recorder.drain_events()); !s) return Error{s.error()};

  const Take& recorded = recorder.takes().back();
  result.keys = static_cast<int>(recorded.keys.size());
  result.duration = recorded.duration();

  if (req.motion == "samples" && !plan->samples.empty()) {
    // Where each sample pose is in the take: motion time m * T is sample m mod #samples.
    nlohmann::json j;
    j["take"] = recorded.name;
    j["seconds_per_sample"] = req.seconds_per_sample;
    j["samples"] = nlohmann::json::array();
    const int n = static_cast<int>(plan->samples.size());
    for (double tt = 0; tt <= result.duration + 1e-9; tt += req.seconds_per_sample) {
      const long m = std::lround((t0 + tt) / req.seconds_per_sample);
      const int s = static_cast<int>(m % n);
      j["samples"].push_back({{"sample", s},
                              {"take_time", tt},
                              {"clip", plan->samples[s].clip_name},
                              {"clip_time", plan->samples[s].time}});
    }
    std::filesystem::path p(req.out_path);
    result.samples_path = (p.parent_path() / (p.stem().string() + ".samples.json")).string();
    std::ofstream f(result.samples_path);
    f << j.dump(2) << "\n";
    if (!f) return Error{result.samples_path + ": cannot write"};
  }

  auto exported = export_takes(*rig, recorder, req.out_path, req.reduction_tolerance_degrees, result);
  if (!exported.ok()) return exported;
  if (!req.keep_journal) {
    std::error_code ec;
    std::filesystem::remove(result.journal_path, ec);
    exported->journal_path.clear();
  }
  return exported;
}

Result<RecordingResult> recover_journal(const std::string& rig_path, const std::string& journal,
                                        const std::string& out_path) {
  auto rig = io::import_gltf(rig_path);
  if (!rig.ok()) return Error{rig.error()};
  auto contents = io::read_take_journal(journal);
  if (!contents.ok()) return Error{contents.error()};
  Recorder recorder = Recorder::for_skeleton(rig->skeleton);
  if (contents->joint_count != recorder.joint_count() || contents->root_count != recorder.root_count())
    return Error{journal + ": recorded for a skeleton of " + std::to_string(contents->joint_count) +
                 " joints, " + rig_path + " has " + std::to_string(recorder.joint_count())};
  int skipped = 0;
  recorder.replay(contents->events, &skipped);
  RecordingResult result;
  result.journal_path = journal;
  for (const Take& t : recorder.takes()) {
    result.keys += static_cast<int>(t.keys.size());
    result.duration = std::max(result.duration, t.duration());
  }
  if (contents->dropped_tail_bytes)
    result.notes.push_back(std::to_string(contents->dropped_tail_bytes) +
                           " bytes of a torn last record dropped");
  if (skipped) result.notes.push_back(std::to_string(skipped) + " journal events did not apply");
  result.notes.push_back(std::to_string(recorder.takes().size()) + " take(s) recovered");
  if (recorder.takes().empty()) return Error{journal + ": no takes to recover"};
  return export_takes(*rig, recorder, out_path, 0, result);
}

}  // namespace tangible::app
