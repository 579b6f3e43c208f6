#include "app/live_host.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include "app/model/session_export.h"
#include "app/rig_with_poses.h"
#include "core/live/live_session.h"
#include "core/live/recorder.h"
#include "hw/device_description.h"
#include "hw/device_simulator.h"
#include "hw/fault_spec.h"
#include "hw/host_link.h"
#include "hw/motion.h"
#include "io/gltf_animation_export.h"
#include "io/gltf_import.h"
#include "io/motion_file.h"
#include "io/plan_json.h"
#include "io/take_journal.h"
#include "io/take_sample_times.h"
#include "io/vrm_animation_export.h"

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

DeviceFrame device_frame(const hw::DeviceState& state) {
  DeviceFrame f;
  f.time = state.time;
  f.connected = state.connected;
  f.parts = physical_parts(state);
  for (const hw::PartState& p : state.parts) {
    if (!p.attached || !p.has_angles) continue;
    PartSample s;
    s.id = p.id;
    s.data_seq = p.data_seq;
    s.arrival = p.data_time;
    s.sensor_angles = p.angles;
    s.messages = p.counters.received - p.counters.duplicates;
    s.lost = p.counters.lost;
    for (const hw::SampleRecord& r : p.recent_samples)  // the newest is the one above
      if (r.time < p.data_time) s.earlier.push_back({r.time, r.angles, r.recovered});
    s.samples = p.counters.samples;
    s.samples_recovered = p.counters.samples_recovered;
    s.samples_lost = p.counters.samples_lost;
    s.longest_gap = p.counters.longest_data_gap;
    s.gaps = p.counters.data_gaps;
    f.samples.push_back(std::move(s));
  }
  return f;
}

int serial_link_baud(const Plan* plan) { return plan ? plan->kit.link_baud : kPaperLinkBaud; }

LiveSessionOptions live_session_options(const std::string& method) {
  LiveSessionOptions o;
  o.frame_period = hw::kDataPeriodSeconds;
  o.poll_period = hw::kPollPeriodSeconds;
  o.method = method;
  return o;
}

namespace {

constexpr double kBindTimeout = 10.0;  // simulated seconds

// The window's File > Export and this share the writing step and the choice of takes
// (app/model/session_export.h).
Result<RecordingResult> export_takes(const Rig& rig, const Recorder& recorder, const std::string& out_path,
                                     double tolerance, RecordingResult result) {
  // A .vrma: the (last) take as VRM Animation, on the character's humanoid map (io/vrm_animation_export.h).
  if (std::string ext = std::filesystem::path(out_path).extension().string();
      ext == ".vrma" || ext == ".VRMA") {
    if (recorder.takes().empty()) return Error{out_path + ": no take was recorded"};
    io::VrmAnimationExportOptions opt;
    opt.reduction_tolerance_degrees = tolerance;
    auto rep = io::export_vrm_animation(rig, recorder.takes().back(), out_path, opt);
    if (!rep.ok()) return Error{rep.error()};
    result.out_path = out_path;
    result.keys_written = static_cast<int>(rep->keys_written);
    result.reduction_error_degrees = rep->max_rotation_error_degrees;
    for (const Take& t : recorder.takes())
      result.gaps.insert(result.gaps.end(), t.gaps.begin(), t.gaps.end());
    return result;
  }
  auto rep = write_takes_file(rig, exportable_takes(recorder, nullptr), out_path, tolerance);
  if (!rep.ok()) return Error{rep.error()};
  result.out_path = out_path;
  result.keys_written = static_cast<int>(rep->keys_written);
  result.keys_recorded = static_cast<int>(rep->keys_recorded);
  result.reduction_error_degrees = rep->max_rotation_error_degrees;
  result.repairs = rep->repairs;
  result.decompressed = rep->decompressed;
  for (const Take& t : recorder.takes()) result.gaps.insert(result.gaps.end(), t.gaps.begin(), t.gaps.end());
  return result;
}

// Free joints plugged beside the plan (req.free_joints > 0), F1 driving the blend shapes through the default
// mapping or the one fitted to the clips (req.propose_mapping); the mapping goes to `live` (it must outlive
// the session: the caller holds it).
Status plug_free_joints(const SimulatedRecording& req, const Rig& rig, const std::string& plan_name,
                        hw::DeviceDescription& device, MorphMapping& mapping, RecordingResult& result,
                        LiveSession& live) {
  const int morph_channels = rig.mesh.morph_channel_count();
  if (Status s = hw::add_free_joints(device, req.free_joints); !s) return Error{plan_name + ": " + s.error()};
  const MorphSource f1{MorphSourceKind::kFreeJoint, 0};
  mapping = default_morph_mapping(morph_channels, f1);
  result.mapping_note = "the default mapping (bend a +/-, twist, bend b -> the first four blend shapes)";
  if (req.propose_mapping) {
    // Fitted to the clips through the joint whose angles explain the weights best (smallest RMS).
    Result<MorphFit> fit = Error{"no joint"};
    int joint = -1;
    for (int j = 0; j < rig.skeleton.joint_count(); ++j) {
      auto f = propose_morph_mapping(rig, f1, morph_fit_joint_of_skeleton(rig.skeleton, j));
      if (!f.ok()) return Error{req.rig_path + ": " + f.error()};
      if (!fit.ok() || f->rms < fit->rms) {
        fit = std::move(f);
        joint = j;
      }
    }
    if (!fit.ok()) return Error{req.rig_path + ": " + fit.error()};
    mapping = fit->mapping;
    char line[200];
    std::snprintf(line, sizeof line, "fitted to %d sample poses through joint %s (RMS weight error %.3f)",
                  fit->sample_count, rig.skeleton.names[joint].c_str(), fit->rms);
    result.mapping_note = fit->fitted ? line : result.mapping_note + " (no clip animates the blend shapes)";
  }
  if (Status s = live.set_morph_mapping(&mapping); !s) return Error{req.rig_path + ": " + s.error()};
  return {};
}

// The simulated device's motion: the plan's sample poses, random, or a motion file.
Result<hw::Motion> simulated_motion(const SimulatedRecording& req, const Plan& plan,
                                    const hw::DeviceDescription& device) {
  Result<hw::Motion> motion = Error{"--motion must be samples, random or file"};
  if (req.motion == "samples") {
    motion = hw::Motion::from_samples(plan, device, req.seconds_per_sample);
  } else if (req.motion == "random") {
    motion = hw::Motion::random(device, 1);
  } else if (req.motion == "file") {
    auto keys = io::read_motion_file(req.motion_file, device.joint_count());
    motion = keys.ok() ? hw::Motion::from_keys(device, std::move(keys).value())
                       : Result<hw::Motion>(Error{keys.error()});
  }
  return motion;
}

// Where each sample pose is in the take (--motion samples): motion time m * T is sample m mod #samples;
// written beside the output as <stem>.samples.json (result.samples_path).
Status write_sample_times(const SimulatedRecording& req, const Plan& plan, const Take& recorded, double t0,
                          double lead, RecordingResult& result) {
  std::vector<io::TakeSampleTime> times;
  const int n = static_cast<int>(plan.samples.size());
  for (double tt = lead; tt <= result.duration + 1e-9; tt += req.seconds_per_sample) {
    const long m = std::lround((t0 + tt) / req.seconds_per_sample);
    const int s = static_cast<int>(m % n);
    times.push_back({s, tt, plan.samples[s].clip_name, plan.samples[s].time});
  }
  std::filesystem::path p(req.out_path);
  result.samples_path = (p.parent_path() / (p.stem().string() + ".samples.json")).string();
  return io::write_take_sample_times(result.samples_path, recorded.name, req.seconds_per_sample, times);
}

}  // namespace

Result<RecordingResult> record_simulated_session(const SimulatedRecording& req) {
  auto rig = load_rig_with_poses(req.rig_path, req.poses, req.announce_poses ? "record" : nullptr);
  if (!rig.ok()) return Error{rig.error()};
  // No plan: a character with only blend shapes (nothing to reduce), driven by free joints alone.
  auto plan = req.plan_path.empty() ? Result<Plan>(Plan{}) : io::read_plan(req.plan_path);
  if (!plan.ok()) return Error{plan.error()};
  if (req.plan_path.empty() && (req.free_joints == 0 || !rig->report.morph_only))
    return Error{req.rig_path + ": a plan is needed (--plan): the character has bones to drive"};
  const std::string plan_name = req.plan_path.empty() ? req.rig_path + " (no plan)" : req.plan_path;
  const int morph_channels = rig->mesh.morph_channel_count();
  if (req.free_joints > 0 && morph_channels == 0)
    return Error{req.rig_path + ": has no blend shapes for the free joints to drive"};
  Recorder recorder = Recorder::for_skeleton(rig->skeleton, req.free_joints > 0 ? morph_channels : 0);
  auto session = LiveSession::create(*rig, *plan, recorder, live_session_options(req.method));
  if (!session.ok()) return Error{plan_name + ": does not fit " + req.rig_path + ": " + session.error()};
  LiveSession& live = **session;
  auto device = hw::describe_device(*plan);
  if (!device.ok()) return Error{plan_name + ": " + device.error()};
  MorphMapping mapping;
  RecordingResult result;
  if (req.free_joints > 0)
    if (Status s = plug_free_joints(req, *rig, plan_name, *device, mapping, result, live); !s) return Error{s.error()};
  auto faults = hw::parse_fault_spec(req.faults);
  if (!faults.ok()) return Error{faults.error()};
  Result<hw::Motion> motion = simulated_motion(req, *plan, *device);
  if (!motion.ok()) return Error{motion.error()};
  const double loop = motion->duration();
  hw::DeviceSimulator sim(*device, std::move(motion).value(), *faults);
  hw::HostLink link;
  const std::vector<uint8_t> poll = hw::HostLink::poll_frame();

  result.journal_path = req.journal.empty() ? req.out_path + ".journal" : req.journal;
  auto journal =
      io::TakeJournalWriter::create(result.journal_path, recorder.joint_count(), recorder.root_count());
  if (!journal.ok()) return Error{journal.error()};
  double t = 0, t0 = 0;     // simulated host seconds: now, and the take's start
  double journaled_to = 0;  // take time of the latest key on disk (keys carry device sample times)
  live.journal_sink = [&](std::vector<RecorderEvent> events) -> Status {
    if (Status s = journal->append(events); !s) return s;
    for (const RecorderEvent& e : events)
      for (const TakeKey& k : e.keys) journaled_to = std::max(journaled_to, k.time);
    if (req.on_journal_flush) req.on_journal_flush(journaled_to);
    return {};
  };
  // The simulated device is exact: identity calibration. (The GUI's Calibrate button fills this in.)
  const DeviceCalibration calibration;

  const auto wall0 = std::chrono::steady_clock::now();
  auto step = [&] {  // one poll period of the simulated device and the host, then one session step
    sim.host_write(poll.data(), poll.size());
    t += hw::kPollPeriodSeconds;
    sim.advance_to(t);
    const std::vector<uint8_t> bytes = sim.host_read();
    link.feed(bytes.data(), bytes.size(), t);
    link.tick(t);
    if (req.realtime) std::this_thread::sleep_until(wall0 + std::chrono::duration<double>(t));
    live.step(device_frame(link.snapshot(t)), calibration);
  };

  // Bind: wait until the topology matches the plan.
  while (!live.bound()) {
    step();
    if (t > kBindTimeout) {
      std::string why = plan_name + ": the device did not bind within 10 s:";
      for (const std::string& d : live.binding().differences) why += "\n  " + d;
      return Error{why};
    }
  }
  result.bind_seconds = t;

  // Start `lead` before a sample boundary so that sample poses fall on known take times with genuine keys
  // on both sides (a take's first key comes with the parts' first samples after its start).
  const double period = req.motion == "samples" ? req.seconds_per_sample : hw::kDataPeriodSeconds;
  const double lead = req.motion == "samples" ? 0.1 : 0.0;
  t0 = std::ceil((t + 0.1 + lead) / period - 1e-9) * period - lead;
  while (t < t0 - 1e-9) step();
  const double length = req.seconds > 0 ? req.seconds : loop;
  std::vector<uint64_t> data_before;
  auto free_data = [&]() -> uint64_t {
    if (live.binding().free_joints.empty()) return 0;
    auto it = link.decoder().parts().find(live.binding().free_joints.front());
    return it == link.decoder().parts().end() ? 0 : it->second.data;
  };
  const uint64_t free_before = free_data();
  auto data_counts = [&] {
    std::vector<uint64_t> out;
    for (size_t i = 0; i < plan->parts.size(); ++i) {
      if (plan->parts[i].kind != PartKind::kJoint) continue;
      auto it = link.decoder().parts().find(live.binding().part_ids[i]);
      out.push_back(it == link.decoder().parts().end() ? 0 : it->second.data);
    }
    return out;
  };
  // Samples the bound joint parts sent (arrived, recovered, lost), per part; `recovered`: only those
  // recovered from the next message.
  auto sent_counts = [&](bool recovered) {
    std::vector<uint64_t> out;
    for (size_t i = 0; i < plan->parts.size(); ++i) {
      if (plan->parts[i].kind != PartKind::kJoint) continue;
      auto it = link.decoder().parts().find(live.binding().part_ids[i]);
      out.push_back(it == link.decoder().parts().end() ? 0
                    : recovered                         ? it->second.samples_recovered
                                                        : it->second.samples_sent());
    }
    return out;
  };
  const std::vector<uint64_t> sent_before = sent_counts(false), recovered_before = sent_counts(true);
  data_before = data_counts();
  auto take = live.begin_take(req.take_name, t);
  if (!take.ok()) return Error{take.error()};
  while (t - t0 < length - 1e-9) {
    step();
    if (!live.last_error().empty()) return Error{result.journal_path + ": " + live.last_error()};
  }
  if (Status s = live.end_take(t); !s) return Error{s.error()};
  result.data_messages = data_counts();
  result.free_data_messages = free_data() - free_before;
  for (size_t k = 0; k < result.data_messages.size(); ++k) result.data_messages[k] -= data_before[k];
  result.samples_sent = sent_counts(false);
  result.samples_recovered = sent_counts(true);
  for (size_t k = 0; k < result.samples_sent.size(); ++k) {
    result.samples_sent[k] -= sent_before[k];
    result.samples_recovered[k] -= recovered_before[k];
  }
  for (size_t i = 0; i < plan->parts.size(); ++i) {
    if (plan->parts[i].kind != PartKind::kJoint) continue;
    result.part_labels.push_back(plan->parts[i].label);
    result.part_keys.push_back(live.part_keys()[i]);
  }
  result.link = live.link_quality();

  const Take& recorded = recorder.takes().back();
  result.keys = static_cast<int>(recorded.keys.size());
  result.weights_keys = static_cast<int>(channel_keys(recorded, kWeightsChannel).size());
  result.duration = recorded.duration();

  if (req.motion == "samples" && !plan->samples.empty())
    if (Status s = write_sample_times(req, *plan, recorded, t0, lead, result); !s) return Error{s.error()};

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
  return export_takes(*rig, recorder, out_path, kDefaultKeyToleranceDegrees, result);
}

}  // namespace tangible::app
