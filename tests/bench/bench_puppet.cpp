// One frame of a mouse-puppet drag on the demo dragon (issue 14): the IK update for all effectors of the
// plan (each following a target that moves a little every frame, warm start from the previous frame's pose)
// with the pose-space fill inside the solve. Target: < 1 ms (a drag must feel immediate at 60 fps).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "core/device/retarget.h"
#include "core/pose_space/pose_interpolator_factory.h"
#include "core/pose_space/pose_space_samples.h"
#include "core/puppet/puppet_choice.h"
#include "core/puppet/puppet_effectors.h"
#include "core/puppet/puppet_ik.h"
#include "core/puppet/puppet_session.h"
#include "core/reduction/reduction.h"
#include "io/gltf_import.h"
#include "io/kit_json.h"

namespace {

using namespace tangible;

struct PuppetBenchSetup {
  Rig rig;
  Plan plan;
};

const PuppetBenchSetup& puppet_setup() {
  static const PuppetBenchSetup s = [] {
    PuppetBenchSetup x;
    auto rig = io::import_gltf(TANGIBLE_SOURCE_DIR "/assets/dragon.glb");
    auto kit = io::read_kit(TANGIBLE_SOURCE_DIR "/assets/kits/default.json");
    if (!rig.ok() || !kit.ok()) {
      std::fprintf(stderr, "bench_puppet: %s\n", (!rig.ok() ? rig.error() : kit.error()).c_str());
      std::exit(1);
    }
    x.rig = std::move(rig.value());
    auto plan = reduce(x.rig, *kit, ReductionOptions{});
    if (!plan.ok()) {
      std::fprintf(stderr, "bench_puppet: %s\n", plan.error().c_str());
      std::exit(1);
    }
    x.plan = std::move(plan.value());
    return x;
  }();
  return s;
}

// Every effector reaches for its own point on a small circle (1% of the bind diagonal) that advances one
// step per frame: one solve (every chain's joints free, all targets, warm start) with the fill inside.
// Arg 2: the puppet's solver as PuppetSession runs it since issue 27: arg 1's, then the residual stage
// (every bone above an effector free, the fill held) past 0.1% of the diagonal, the soft joint limits from
// the samples and the kit, and the full-IK guard past 1% of the diagonal (PuppetOptions), with the
// settings the session chooses for the dragon (PuppetSession::create: displacement weight, limit weight,
// example starts). Arg 1: the solver of issue 14
// (displacement-weighted regularisation, the pose space's keys as example starts past PuppetOptions'
// example_threshold, no residual stage); arg 0: every radian costs the same and no example starts.
void puppet_drag_frame(benchmark::State& state) {
  const bool current = state.range(0) != 0;
  const bool residual = state.range(0) == 2;

  const PuppetBenchSetup& s = puppet_setup();
  const Skeleton& sk = s.rig.skeleton;
  auto rt = make_retarget(s.plan, sk);
  auto samples = rt.ok() ? pose_space_samples(s.plan, *rt, sk, s.rig.samples)
                         : Result<PoseSpaceSamples>(Error(rt.error()));
  if (!samples.ok()) {
    state.SkipWithError(samples.error().c_str());
    return;
  }
  std::unique_ptr<PoseInterpolator> interp = make_pose_interpolator(default_pose_interpolator());
  if (!interp || !interp->build(*samples)) {
    state.SkipWithError("interpolator");
    return;
  }
  IkFill fill;
  fill.interpolator = interp.get();
  fill.controlled = rt->bones;
  fill.keep_roots = false;
  if (current) fill.examples = samples->keys;
  auto made = PuppetIk::create(sk, bind_diagonal(sk), fill);
  if (!made.ok()) {
    state.SkipWithError(made.error().c_str());
    return;
  }
  PuppetIk& ik = *made;
  const std::vector<PuppetEffector> effectors = puppet_effectors(s.plan, sk);
  std::vector<int> free;
  for (const PuppetEffector& e : effectors)
    for (int b : e.chain_bones)
      if (sk.parents[b] >= 0 && std::find(free.begin(), free.end(), b) == free.end()) free.push_back(b);
  if (!ik.set_free(free)) {
    state.SkipWithError("set_free");
    return;
  }
  std::vector<int> tips;
  for (const PuppetEffector& e : effectors) tips.push_back(e.joint);
  const std::vector<int> above = puppet_bones_above(sk, tips);
  if (residual && (!ik.set_residual(above) ||
                   !ik.set_limits(puppet_sample_limits(sk, *samples, &*rt, s.plan.kit.joint)))) {
    state.SkipWithError("set_residual");
    return;
  }
  Pose pose = bind_pose(sk);
  ik.fill(pose);
  std::vector<Eigen::Vector3d> centre;
  for (const PuppetEffector& e : effectors) centre.push_back(ik.world()[e.joint].block<3, 1>(0, 3));
  std::vector<IkTarget> targets(effectors.size());
  std::vector<Eigen::Quaterniond> reference(pose.local.size());
  const double radius = 0.01 * ik.diagonal();
  IkOptions options = PuppetOptions{}.ik;  // what the session solves with, 8 iterations a frame
  options.max_iterations = 8;
  if (!current) {
    options.displacement_weight = 0.0;
    options.example_starts = 0;
  }
  if (!residual) options.guard_threshold = -1.0;  // the guard needs the residual stage anyway
  if (residual) {
    auto session = PuppetSession::create(s.rig, s.plan);  // the per-character choice
    if (!session.ok()) {
      state.SkipWithError(session.error().c_str());
      return;
    }
    const IkOptions& chosen = session->options.ik;  // the choice as the puppet applies it
    options.displacement_weight = chosen.displacement_weight;
    options.limit_weight = chosen.limit_weight;
    options.example_starts = chosen.example_starts;
  }
  double iterations = 0.0;
  int frame = 0;
  double worst = 0.0;
  for (auto _ : state) {
    const double a = 0.05 * frame++;
    for (size_t e = 0; e < effectors.size(); ++e)
      targets[e] = {effectors[e].joint,
                    centre[e] + radius * Eigen::Vector3d(std::cos(a + e), std::sin(a + e), 0.5 * std::sin(a)),
                    1.0};
    for (size_t j = 0; j < pose.local.size(); ++j) reference[j] = pose.local[j].rotation;  // warm start
    const IkResult r = ik.solve(pose, reference, targets, options);
    benchmark::DoNotOptimize(r.objective);
    worst = std::max(worst, r.max_error);
    iterations += r.iterations;
  }
  state.counters["iterations_per_frame"] = iterations / std::max<double>(1, frame);
  state.counters["effectors"] = static_cast<double>(effectors.size());
  state.counters["free_joints"] = static_cast<double>(free.size());
  state.counters["residual_joints"] = residual ? static_cast<double>(above.size()) : 0.0;
  state.counters["worst_error_pct_of_diag"] = 100.0 * worst;
  state.SetLabel(std::string("fill ") + std::string(interp->name()));
}
BENCHMARK(puppet_drag_frame)
    ->ArgName("solver")
    ->Arg(2)
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// The puppet's creation on the dragon with the per-character choice of its solver settings (arg 1:
// PuppetSession::create's leave-one-out over the samples, puppet_choice.h) and without (arg 0); the
// difference is the choice's cost (goal: < 2 s on every rig; pose-eval prints it per rig).
void puppet_session_create(benchmark::State& state) {
  const PuppetBenchSetup& s = puppet_setup();
  for (auto _ : state) {
    auto session = PuppetSession::create(s.rig, s.plan, "", nullptr, state.range(0) != 0);
    if (!session.ok()) {
      state.SkipWithError(session.error().c_str());
      return;
    }
    benchmark::DoNotOptimize(session->solver_choice().loo_error);
  }
}
BENCHMARK(puppet_session_create)
    ->ArgName("choose")
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
