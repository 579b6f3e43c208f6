// Frame cost of GPU morph targets (issue 18) on the demo dragon, offscreen (EGL surfaceless, llvmpipe on
// this machine), 1280 x 800, the mesh pass alone: set_pose (skinning matrices and weights uploaded), draw,
// glFinish. Cases: the dragon as it is (no morph targets: the path every character without blend shapes
// takes), then with 96 generated targets in two groups (half and a quarter of its vertices) at all weights 0,
// 8 weights and all 96 non-zero; and the corpus RobotExpressive (when ../shared/corpus is there) with its own
// 3 expressions (one group, the head) at 0 and all at 0.5. Run with --benchmark_repetitions=5 and quote the
// medians.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>

#include "core/rig/clip_sampling.h"
#include "io/gltf_import.h"
#include "render/character_scene.h"
#include "render/offscreen_context.h"
#include "render/render_target.h"
#include "render/scene_renderer.h"

namespace {

using namespace tangible;
using namespace tangible::render;

constexpr int kWidth = 1280, kHeight = 800;

struct MorphBenchSetup {
  std::unique_ptr<OffscreenContext> context;
  Rig plain, morphed;
  Pose pose;  // a clip pose of the dragon
};

void add_bench_group(SkinnedMesh& mesh, int first, int count, int targets, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-0.01f, 0.01f);
  MorphGroup g;
  g.name = "bench" + std::to_string(mesh.morphs.size());
  g.first_vertex = first;
  g.vertex_count = count;
  for (int k = 0; k < targets; ++k) {
    MorphTarget t;
    t.name = g.name + " " + std::to_string(k);
    t.position_deltas.resize(count, 3);
    t.normal_deltas.resize(count, 3);
    for (int i = 0; i < count; ++i) {
      t.position_deltas.row(i) << u(rng), u(rng), u(rng);
      t.normal_deltas.row(i) << 10 * u(rng), 10 * u(rng), 10 * u(rng);
    }
    g.targets.push_back(std::move(t));
  }
  g.default_weights.assign(targets, 0.0f);
  mesh.morphs.push_back(std::move(g));
}

MorphBenchSetup& bench_setup() {
  static MorphBenchSetup s = [] {
    MorphBenchSetup x;
    auto context = OffscreenContext::create();
    auto rig = io::import_gltf(TANGIBLE_SOURCE_DIR "/assets/dragon.glb");
    if (!context.ok() || !rig.ok()) {
      std::fprintf(stderr, "bench_morph_render: %s\n", (!context.ok() ? context.error() : rig.error()).c_str());
      std::exit(1);
    }
    x.context = std::move(*context);
    x.plain = std::move(*rig);
    x.plain.mesh.morphs.clear();
    x.morphed = x.plain;
    const int nv = x.plain.mesh.vertex_count();
    std::mt19937 rng(18);
    add_bench_group(x.morphed.mesh, 0, nv / 2, 64, rng);
    add_bench_group(x.morphed.mesh, nv / 2, nv / 4, 32, rng);
    x.pose = x.plain.clips.empty() ? bind_pose(x.plain.skeleton)
                                   : sample_clip(x.plain.skeleton, x.plain.clips[0], 0.4 * x.plain.clips[0].duration);
    std::fprintf(stderr, "bench_morph_render: dragon %d vertices, %d triangles, %s\n", nv,
                 x.plain.mesh.triangle_count(), x.context->description().c_str());
    return x;
  }();
  return s;
}

// Frames of `rig` at `pose`, its first `active` channels (spread over all) at 0.5, the rest 0 (active -1:
// pose.weights left as they are).
void run_frames(benchmark::State& state, const Rig& rig, Pose pose, int active) {
  auto scene = CharacterScene::create(rig);
  auto target = RenderTarget::create(kWidth, kHeight);
  if (!scene.ok() || !target.ok()) {
    state.SkipWithError((!scene.ok() ? scene.error() : target.error()).c_str());
    return;
  }
  SceneRenderer renderer;
  (*scene)->add_to(renderer);
  (*scene)->skeleton_pass().enabled = false;
  (*scene)->grid_pass().enabled = false;
  OrbitCamera camera;
  (*scene)->frame_camera(camera, static_cast<float>(kWidth) / kHeight);
  if (active >= 0) {
    const int channels = rig.mesh.morph_channel_count();
    pose.weights.assign(channels, 0.0f);
    for (int m = 0; m < active; ++m) pose.weights[(m * channels) / std::max(active, 1)] = 0.5f;
  }
  target->bind();
  int frame = 0;
  for (auto _ : state) {
    pose.local[0].translation.x() += (frame++ % 2 ? 1e-4 : -1e-4);  // a new pose every frame
    if (!(*scene)->set_pose(pose).ok()) {
      state.SkipWithError("set_pose failed");
      return;
    }
    renderer.render(camera, kWidth, kHeight, 1.0f, 0.0);
    glFinish();
  }
  state.counters["active_targets"] = active;
}

// active: how many weights are non-zero (-1: the rig without morph targets).
void morph_frame(benchmark::State& state) {
  const int active = static_cast<int>(state.range(0));
  MorphBenchSetup& s = bench_setup();
  run_frames(state, active < 0 ? s.plain : s.morphed, s.pose, active);
}

void robot_frame(benchmark::State& state) {
  bench_setup();  // the context
  static const auto robot = io::import_gltf(TANGIBLE_SOURCE_DIR "/../shared/corpus/RobotExpressive/RobotExpressive.glb");
  if (!robot.ok() || robot->mesh.morph_channel_count() == 0) {
    state.SkipWithError(robot.ok() ? "RobotExpressive: no morph targets read" : robot.error().c_str());
    return;
  }
  const int active = static_cast<int>(state.range(0));
  run_frames(state, *robot, sample_clip(robot->skeleton, robot->clips[0], 0.5 * robot->clips[0].duration),
             std::min(active, robot->mesh.morph_channel_count()));
}

}  // namespace

BENCHMARK(morph_frame)->Arg(-1)->Arg(0)->Arg(8)->Arg(96)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(robot_frame)->Arg(0)->Arg(3)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

BENCHMARK_MAIN();
