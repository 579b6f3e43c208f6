// Pose-space interpolation speed (issue 5): one query and one build on the demo dragon (110 bones) with
// all the plan's samples, for each method. Targets: query < 20 us, build < 10 ms. The plan comes from
// reducing the dragon with the default kit in the set-up (not timed). The sample data (including the
// refit of the filled bones, pose_space_samples.h) is timed separately: it is made once per plan.
// Set-ups are made lazily (inside the first benchmark), never during static initialisation.
// A synthetic 110-bone rig (tests/pose_space_fixture.h) gives the same figures without any asset.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>

#include "core/pose_space/pose_interpolator_factory.h"
#include "core/pose_space/pose_space_samples.h"
#include "core/reduction/reduction.h"
#include "core/device/retarget.h"
#include "io/gltf_import.h"
#include "io/kit_json.h"
#include "pose_space_fixture.h"

namespace {

using namespace tangible;

struct Setup {
  Rig rig;
  Plan plan;
  Retarget retarget;
  PoseSpaceSamples samples;
};

Setup make_setup(Rig rig, Plan plan) {
  Setup x;
  x.rig = std::move(rig);
  x.plan = std::move(plan);
  auto rt = make_retarget(x.plan, x.rig.skeleton);
  if (!rt.ok()) {
    std::fprintf(stderr, "bench_pose_space: %s\n", rt.error().c_str());
    std::exit(1);
  }
  x.retarget = std::move(*rt);
  auto s = pose_space_samples(x.plan, x.retarget, x.rig.skeleton, x.rig.samples);
  if (!s.ok()) {
    std::fprintf(stderr, "bench_pose_space: %s\n", s.error().c_str());
    std::exit(1);
  }
  x.samples = std::move(*s);
  return x;
}

const Setup& dragon() {
  static const Setup s = [] {
    io::ImportOptions o;
    o.load_mesh = true;  // node weights for the reduction come from the mesh
    auto rig = io::import_gltf(TANGIBLE_SOURCE_DIR "/assets/dragon.glb", o);
    auto kit = io::read_kit(TANGIBLE_SOURCE_DIR "/assets/kits/default.json");
    if (!rig.ok() || !kit.ok()) {
      std::fprintf(stderr, "bench_pose_space: %s\n", (!rig.ok() ? rig.error() : kit.error()).c_str());
      std::exit(1);
    }
    ReductionOptions ro;
    ro.max_samples = 0;  // all sample poses
    auto plan = reduce(*rig, *kit, ro);
    if (!plan.ok()) {
      std::fprintf(stderr, "bench_pose_space: %s\n", plan.error().c_str());
      std::exit(1);
    }
    return make_setup(std::move(*rig), std::move(*plan));
  }();
  return s;
}

const Setup& synthetic() {
  static const Setup s = [] {
    test::PoseSpaceFixture f = test::make_pose_space_fixture(110, 8, 29, 5);
    return make_setup(std::move(f.rig), std::move(f.plan));
  }();
  return s;
}

void counters(benchmark::State& state, const Setup& s) {
  state.counters["joints"] = s.rig.skeleton.joint_count();
  state.counters["driven"] = static_cast<double>(s.retarget.bones.size());
  state.counters["samples"] = s.samples.sample_count();
}

void query(benchmark::State& state, const Setup& (*get)(), const char* method) {
  const Setup& s = get();
  auto p = make_pose_interpolator(method);
  if (Status st = p->build(s.samples); !st) {
    state.SkipWithError(st.error().c_str());
    return;
  }
  // Every query is a new device pose: blends of consecutive samples' keys.
  const int S = s.samples.sample_count(), C = static_cast<int>(s.samples.controlled.size());
  std::vector<std::vector<Eigen::Quaterniond>> keys;
  for (int i = 0; i < S; ++i)
    for (int k = 1; k < 10; ++k) {
      std::vector<Eigen::Quaterniond> key(C);
      for (int c = 0; c < C; ++c)
        key[c] = s.samples.keys[i][c].slerp(0.1 * k, s.samples.keys[(i + 1) % S][c]);
      keys.push_back(std::move(key));
    }
  std::vector<Eigen::Quaterniond> out(s.rig.skeleton.joint_count());
  size_t k = 0;
  for (auto _ : state) {
    p->query(keys[k], out);
    benchmark::DoNotOptimize(out.data());
    k = k + 1 == keys.size() ? 0 : k + 1;
  }
  counters(state, s);
}

void build(benchmark::State& state, const Setup& (*get)(), const char* method) {
  const Setup& s = get();
  auto p = make_pose_interpolator(method);
  for (auto _ : state) {
    Status st = p->build(s.samples);
    benchmark::DoNotOptimize(st);
  }
  counters(state, s);
}

void samples(benchmark::State& state, const Setup& (*get)()) {
  const Setup& s = get();
  for (auto _ : state) {
    auto x = pose_space_samples(s.plan, s.retarget, s.rig.skeleton, s.rig.samples);
    benchmark::DoNotOptimize(x);
  }
  counters(state, s);
}

#define POSE_SPACE_BENCH(method)                                                                      \
  BENCHMARK_CAPTURE(query, dragon_##method, dragon, #method)->Unit(benchmark::kMicrosecond);          \
  BENCHMARK_CAPTURE(build, dragon_##method, dragon, #method)->Unit(benchmark::kMillisecond);          \
  BENCHMARK_CAPTURE(query, synthetic110_##method, synthetic, #method)->Unit(benchmark::kMicrosecond); \
  BENCHMARK_CAPTURE(build, synthetic110_##method, synthetic, #method)->Unit(benchmark::kMillisecond);

POSE_SPACE_BENCH(delaunay)
POSE_SPACE_BENCH(rbf)
POSE_SPACE_BENCH(idw)
// auto: build = the choice of configuration by leave-one-out (issue 17), query = the chosen one's.
BENCHMARK_CAPTURE(query, dragon_auto, dragon, "auto")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(build, dragon_auto, dragon, "auto")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(query, dragon_rbf_gaussian, dragon, "rbf-gaussian")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(samples, dragon_refit_data, dragon)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
