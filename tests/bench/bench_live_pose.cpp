// Per-frame cost of the live path on the demo dragon: joint angles -> joint rotations -> retargeting ->
// pose-space interpolation -> full pose -> world and skinning matrices (core/live/live_pose.h). Target: < 0.2 ms.
// live_session_recording: the whole session step while a take is recorded (core/live/live_session.h): every
// part sends a new DATA message every frame (20 ms), so each step makes every part's channel key, one filled
// key (its own pose pass) and the live pose.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>

#include "core/live/live_pose.h"
#include "core/live/live_session.h"
#include "core/reduction/reduction.h"
#include "io/gltf_import.h"
#include "io/kit_json.h"

namespace {

using namespace tangible;

struct Setup {
  Rig rig;
  Plan plan;
  std::vector<std::vector<JointAngles>> angles;  // the plan samples' device poses as angles
};

const Setup& setup() {
  static const Setup s = [] {
    Setup x;
    auto rig = io::import_gltf(TANGIBLE_SOURCE_DIR "/assets/dragon.glb");
    auto kit = io::read_kit(TANGIBLE_SOURCE_DIR "/assets/kits/default.json");
    if (!rig.ok() || !kit.ok()) {
      std::fprintf(stderr, "bench_live_pose: %s\n", (!rig.ok() ? rig.error() : kit.error()).c_str());
      std::exit(1);
    }
    x.rig = std::move(rig.value());
    auto plan = reduce(x.rig, *kit, ReductionOptions{});
    if (!plan.ok()) {
      std::fprintf(stderr, "bench_live_pose: %s\n", plan.error().c_str());
      std::exit(1);
    }
    x.plan = std::move(plan.value());
    for (const PlanSample& s : x.plan.samples) {
      std::vector<JointAngles> a(x.plan.parts.size());
      for (size_t i = 0; i < a.size(); ++i)
        if (x.plan.parts[i].kind == PartKind::kJoint)
          a[i] = joint_angles_from_rotation(s.device_rotations[i]);
      x.angles.push_back(std::move(a));
    }
    return x;
  }();
  return s;
}

void live_pose_frame(benchmark::State& state, const char* method) {
  const Setup& s = setup();
  auto lp = LivePose::create(s.rig, s.plan, method);
  if (!lp.ok()) {
    state.SkipWithError(lp.error().c_str());
    return;
  }
  // Blend between consecutive sample poses so that every frame is a new device pose.
  std::vector<JointAngles> frame(s.plan.parts.size());
  size_t k = 0;
  double u = 0;
  for (auto _ : state) {
    const auto& a = s.angles[k % s.angles.size()];
    const auto& b = s.angles[(k + 1) % s.angles.size()];
    for (size_t i = 0; i < frame.size(); ++i) {
      frame[i].twist1 = a[i].twist1 + u * (b[i].twist1 - a[i].twist1);
      frame[i].bend_a = a[i].bend_a + u * (b[i].bend_a - a[i].bend_a);
      frame[i].bend_b = a[i].bend_b + u * (b[i].bend_b - a[i].bend_b);
      frame[i].twist2 = a[i].twist2 + u * (b[i].twist2 - a[i].twist2);
    }
    lp->update_from_angles(frame);
    benchmark::DoNotOptimize(lp->skinning().data());
    u += 0.1;
    if (u >= 1) {
      u = 0;
      ++k;
    }
  }
  state.counters["joints"] = s.rig.skeleton.joint_count();
  state.counters["driven"] = static_cast<double>(lp->retarget().bones.size());
  state.counters["samples"] = static_cast<double>(s.plan.samples.size());
  state.SetLabel(std::string(lp->method()));
}

// The physical tree a plan describes (ids 100 + plan index; phantoms pass their socket on, as
// bind_device reads them).
std::vector<PhysicalPart> physical_tree(const Plan& plan) {
  std::vector<PhysicalPart> out;
  struct Socket {
    uint32_t parent = 0;
    int port = 0;
  };
  std::vector<Socket> below_phantom(plan.parts.size());
  for (size_t i = 0; i < plan.parts.size(); ++i) {
    const PlanPart& p = plan.parts[i];
    Socket s;
    if (p.parent >= 0) {
      const PlanPart& parent = plan.parts[p.parent];
      if (parent.kind == PartKind::kSplitter && parent.phantom)
        s = below_phantom[p.parent];
      else
        s = {100u + static_cast<uint32_t>(p.parent), parent.kind == PartKind::kSplitter ? p.parent_outlet : 0};
    }
    if (p.kind == PartKind::kSplitter && p.phantom) {
      below_phantom[i] = s;
      continue;
    }
    out.push_back({100u + static_cast<uint32_t>(i), true, p.kind, p.splitter_type, s.parent, s.port});
  }
  return out;
}

void live_session_recording(benchmark::State& state) {
  const Setup& s = setup();
  Recorder recorder = Recorder::for_skeleton(s.rig.skeleton);
  auto session = LiveSession::create(s.rig, s.plan, recorder);
  if (!session.ok()) {
    state.SkipWithError(session.error().c_str());
    return;
  }
  LiveSession& live = **session;
  DeviceFrame frame;
  frame.connected = true;
  frame.parts = physical_tree(s.plan);
  const DeviceCalibration calibration;
  auto fill = [&](uint16_t seq, double time) {
    frame.time = time;
    frame.samples.clear();
    const auto& a = s.angles[(seq / 10) % s.angles.size()];
    for (size_t i = 0; i < s.plan.parts.size(); ++i)
      if (s.plan.parts[i].kind == PartKind::kJoint)
        frame.samples.push_back(
            {.id = 100u + static_cast<uint32_t>(i),
             .data_seq = seq,
             .arrival = time,
             .sensor_angles = {a[i].twist1 + 1e-3 * seq, a[i].bend_a, a[i].bend_b, a[i].twist2}});
  };
  fill(1, 0.0);
  live.step(frame, calibration);
  if (!live.bound() || !live.begin_take("bench", 0.0).ok()) {
    state.SkipWithError("the plan's own tree did not bind");
    return;
  }
  uint16_t seq = 1;
  double t = 0.0;
  for (auto _ : state) {
    ++seq;
    t += 0.02;
    fill(seq, t);
    benchmark::DoNotOptimize(live.step(frame, calibration));
    if (seq % 500 == 0) {  // keep the take bounded (10 s): a new one
      state.PauseTiming();
      (void)live.end_take(t);
      recorder = Recorder::for_skeleton(s.rig.skeleton);
      (void)live.begin_take("bench", t);
      state.ResumeTiming();
    }
  }
  state.counters["parts"] = static_cast<double>(live.live().retarget().bones.size());
}

BENCHMARK(live_session_recording)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(live_pose_frame, default_method, "")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(live_pose_frame, delaunay, "delaunay")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(live_pose_frame, rigid, "rigid")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
