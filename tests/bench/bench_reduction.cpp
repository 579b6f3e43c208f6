// Reduction speed (issue 4): full reduce() of the demo dragon (about 110 bones, all its sample poses)
// with 8 joints + 2 splitters on 2 threads (target < 1 s), a synthetic 110-bone rig, and one pose fit.
#include <random>

#include <benchmark/benchmark.h>

#include "core/reduction/node_weights.h"
#include "core/reduction/pose_fit.h"
#include "core/reduction/reduction.h"
#include "io/gltf_import.h"
#include "io/kit_json.h"
#include "tests/random_draws.h"

using namespace tangible;

namespace {

Kit bench_kit() {
  Result<Kit> k = io::read_kit(std::string(TANGIBLE_SOURCE_DIR) + "/assets/kits/bench-8-2.json");
  return k ? *k : Kit{};
}

// A 110-bone creature: spine of 20, neck+head 10, tail 20, 4 legs x 8, 2 wings x 14.
Rig synthetic_rig(int samples) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  Rig rig;
  Skeleton& sk = rig.skeleton;
  auto add = [&](int parent, Eigen::Vector3d offset) {
    sk.names.push_back("b" + std::to_string(sk.names.size()));
    sk.parents.push_back(parent);
    sk.gltf_nodes.push_back(static_cast<int>(sk.gltf_nodes.size()));
    Trs t;
    t.translation = offset;
    sk.bind_local.push_back(t);
    sk.default_local.push_back(t);
    sk.root_parent_world.push_back(Eigen::Matrix4d::Identity());
    sk.deforming.push_back(1);
    return static_cast<int>(sk.names.size()) - 1;
  };
  auto chain = [&](int from, int count, Eigen::Vector3d step) {
    for (int i = 0; i < count; ++i) from = add(from, step);
    return from;
  };
  const int root = add(-1, Eigen::Vector3d::Zero());
  int spine = root;
  std::vector<int> spine_nodes;
  for (int i = 0; i < 19; ++i) spine_nodes.push_back(spine = add(spine, {0, 0, 0.1}));
  chain(spine, 10, {0, 0.08, 0.05});
  chain(root, 20, {0, 0, -0.1});
  for (int side : {-1, 1}) {
    chain(spine_nodes[2], 8, {0.03 * side, -0.12, 0});
    chain(spine_nodes[16], 8, {0.03 * side, -0.12, 0});
    chain(spine_nodes[12], 14, {0.12 * side, 0.02, 0});
  }
  for (int s = 0; s < samples; ++s) {
    SamplePose sp;
    sp.clip = 0;
    sp.time = s;
    sp.pose.local = sk.bind_local;
    for (int j = 1; j < sk.joint_count(); ++j) {
      const Eigen::Vector3d w = tangible::test::draw_vector3(n, rng);
      sp.pose.local[j].rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.15 * w.norm(), w.normalized()));
    }
    rig.samples.push_back(sp);
  }
  Clip clip;
  clip.name = "random";
  rig.clips.push_back(clip);
  return rig;
}

void BM_ReduceDemoDragon(benchmark::State& state) {
  io::ImportOptions io_opts;
  Result<Rig> rig = io::import_gltf(std::string(TANGIBLE_SOURCE_DIR) + "/assets/dragon.glb", io_opts);
  if (!rig) {
    state.SkipWithError(rig.error().c_str());
    return;
  }
  ReductionOptions o;
  o.threads = static_cast<int>(state.range(0));
  o.max_samples = 0;  // all sample poses
  const Kit kit = bench_kit();
  for (auto _ : state) {
    Result<Plan> plan = reduce(*rig, kit, o);
    benchmark::DoNotOptimize(plan);
  }
  state.counters["bones"] = rig->skeleton.joint_count();
  state.counters["samples"] = static_cast<double>(rig->samples.size());
}
BENCHMARK(BM_ReduceDemoDragon)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3)->Repetitions(3)->ReportAggregatesOnly(true);

void BM_ReduceSynthetic110(benchmark::State& state) {
  const Rig rig = synthetic_rig(12);
  ReductionOptions o;
  o.threads = static_cast<int>(state.range(0));
  o.max_samples = 0;
  const Kit kit = bench_kit();
  for (auto _ : state) {
    Result<Plan> plan = reduce(rig, kit, o);
    benchmark::DoNotOptimize(plan);
  }
  state.counters["bones"] = rig.skeleton.joint_count();
}
BENCHMARK(BM_ReduceSynthetic110)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3)->Repetitions(3)->ReportAggregatesOnly(true);

void BM_FitPose8Joints(benchmark::State& state) {
  const Rig rig = synthetic_rig(1);
  const ErrorModel m = make_error_model(rig.skeleton, node_weights(rig.skeleton, rig.mesh));
  const SampleTargets t = make_sample_targets(rig.skeleton, m, rig.samples[0].pose, true);
  std::vector<uint8_t> driven(rig.skeleton.joint_count(), 0);
  for (int j : {3, 10, 22, 30, 45, 60, 75, 90}) driven[j] = 1;
  PoseFitResult r;
  for (auto _ : state) benchmark::DoNotOptimize(r = fit_pose(rig.skeleton, m, t, driven));
  state.counters["gn_iterations"] = r.iterations;
}
BENCHMARK(BM_FitPose8Joints)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
