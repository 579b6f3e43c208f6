// Opening a character with a long recorded take (issue 26 item 6): the demo dragon (about 110 bones) with
// a 10-minute continuous take at 60 keys per second written through io's take exporter (keyframe
// reduction at the app's default tolerance), then imported as the window and the CLI open it: target
// < 0.5 s (median). The take moves every joint smoothly and holds still for 2 s of every 10, so the
// near-duplicate test both keeps (moving) and drops (holding) poses. Also the near-duplicate pass alone,
// through the grid and through the pairwise test it replaced.
#include <cmath>
#include <filesystem>

#include <benchmark/benchmark.h>

#include "core/live/recorder.h"
#include "core/rig/clip_sampling.h"
#include "core/rig/distinct_poses.h"
#include "core/rig/forward_kinematics.h"
#include "core/rig/sample_poses.h"
#include "io/gltf_animation_export.h"
#include "io/gltf_import.h"

using namespace tangible;

namespace {

constexpr double kTakeSeconds = 600.0;
constexpr double kKeysPerSecond = 60.0;

// Every joint turns about its own axis by a sum of two sines of incommensurate frequencies (no two
// moving poses repeat); the motion time stops for the last 2 s of every 10 s (the user holds a pose).
Take long_take(const Skeleton& s) {
  Take t;
  t.name = "ten minutes";
  t.mode = TakeMode::kContinuous;
  const std::vector<int> roots = s.roots();
  const int keys = static_cast<int>(kTakeSeconds * kKeysPerSecond);
  for (int k = 0; k <= keys; ++k) {
    TakeKey key;
    key.time = k / kKeysPerSecond;
    const double cycle = std::floor(key.time / 10.0);
    const double motion = cycle * 8.0 + std::min(key.time - cycle * 10.0, 8.0);
    for (int j = 0; j < s.joint_count(); ++j) {
      const Eigen::Vector3d axis = Eigen::Vector3d(std::sin(j + 1.0), std::cos(2.0 * j), 0.5).normalized();
      const double a = 0.35 * std::sin(1.3 * motion + 0.7 * j) + 0.2 * std::sin(0.377 * motion * (1 + 0.01 * j));
      key.rotations.push_back(s.default_local[j].rotation * Eigen::Quaterniond(Eigen::AngleAxisd(a, axis)));
    }
    for (int r : roots)
      key.root_translations.push_back(s.default_local[r].translation +
                                      Eigen::Vector3d(0.05 * std::sin(0.1 * motion), 0, 0));
    t.keys.push_back(std::move(key));
  }
  return t;
}

// The dragon with the take, written once per run to the temp folder.
const std::string& long_take_file() {
  static const std::string path = [] {
    const std::string out = (std::filesystem::temp_directory_path() / "tangible_bench_long_take.glb").string();
    auto rig = io::import_gltf(std::string(TANGIBLE_SOURCE_DIR) + "/assets/dragon.glb");
    if (!rig) return std::string();
    io::AnimationExportOptions options;
    options.reduction_tolerance_degrees = kDefaultKeyToleranceDegrees;
    if (!io::export_gltf_with_takes(*rig, {long_take(rig->skeleton)}, out, options)) return std::string();
    return out;
  }();
  return path;
}

void BM_ImportTenMinuteTake(benchmark::State& state) {
  const std::string& path = long_take_file();
  if (path.empty()) {
    state.SkipWithError("could not write the long-take file");
    return;
  }
  size_t samples = 0;
  int dropped = 0;
  for (auto _ : state) {
    auto rig = io::import_gltf(path);
    if (!rig) {
      state.SkipWithError(rig.error().c_str());
      return;
    }
    samples = rig->samples.size();
    dropped = rig->report.dropped_duplicate_poses;
    benchmark::DoNotOptimize(rig->samples.data());
  }
  state.counters["samples"] = static_cast<double>(samples);
  state.counters["dropped"] = dropped;
  state.counters["file_MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
}
BENCHMARK(BM_ImportTenMinuteTake)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(5);

// The same character without the take (the issue measured 0.03 s on a quiet machine): a yardstick for how
// much a loaded machine slows the number above.
void BM_ImportWithoutTake(benchmark::State& state) {
  for (auto _ : state) {
    auto rig = io::import_gltf(std::string(TANGIBLE_SOURCE_DIR) + "/assets/dragon.glb");
    if (!rig) {
      state.SkipWithError(rig.error().c_str());
      return;
    }
    benchmark::DoNotOptimize(rig->samples.data());
  }
}
BENCHMARK(BM_ImportWithoutTake)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(5);

// The near-duplicate pass alone, on the take's candidate poses (every key time sampled once, outside the
// timing), with the importer's rotation threshold and a translation threshold of 1e-3 of the mesh's
// diagonal: through DistinctPoses (the grid), and through the pairwise test it replaced (the old code: every
// candidate against every kept pose, one repetition: it takes seconds).
struct LongTakeCandidates {
  std::vector<Pose> poses;
  DuplicateThresholds thresholds;
};
const LongTakeCandidates* long_take_candidates() {
  static const LongTakeCandidates* c = []() -> const LongTakeCandidates* {
    const std::string& path = long_take_file();
    if (path.empty()) return nullptr;
    auto rig = io::import_gltf(path);
    if (!rig) return nullptr;
    auto* out = new LongTakeCandidates;
    out->thresholds.rotation = io::ImportOptions{}.duplicate_rotation;
    out->thresholds.translation =
        io::ImportOptions{}.duplicate_translation *
        (rig->mesh.positions.colwise().maxCoeff() - rig->mesh.positions.colwise().minCoeff()).cast<double>().norm();
    const Pose base = default_pose(rig->skeleton);
    for (const Clip& clip : rig->clips)
      for (double t : clip.key_times) {
        Pose p;
        sample_clip(clip, t, base, p);
        out->poses.push_back(std::move(p));
      }
    return out;
  }();
  return c;
}

void BM_DistinctPosesTenMinuteTake(benchmark::State& state) {
  const LongTakeCandidates* c = long_take_candidates();
  if (!c) {
    state.SkipWithError("could not read the long-take file");
    return;
  }
  size_t kept = 0;
  long long comparisons = 0;
  int dimensions = 0;
  for (auto _ : state) {
    DistinctPoses set(c->thresholds);
    for (const Pose& p : c->poses) set.add(SamplePose{0, 0.0, p});
    kept = set.poses().size();
    comparisons = set.comparisons();
    dimensions = set.grid_dimensions();
  }
  state.counters["candidates"] = static_cast<double>(c->poses.size());
  state.counters["kept"] = static_cast<double>(kept);
  state.counters["comparisons_per_pose"] = static_cast<double>(comparisons) / static_cast<double>(c->poses.size());
  state.counters["grid_dims"] = dimensions;
}
BENCHMARK(BM_DistinctPosesTenMinuteTake)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(5);

void BM_PairwiseTenMinuteTake(benchmark::State& state) {
  const LongTakeCandidates* c = long_take_candidates();
  if (!c) {
    state.SkipWithError("could not read the long-take file");
    return;
  }
  size_t kept_count = 0;
  for (auto _ : state) {
    std::vector<const Pose*> kept;
    for (const Pose& p : c->poses) {
      bool duplicate = false;
      for (const Pose* k : kept)
        if (near_duplicate(*k, p, c->thresholds)) {
          duplicate = true;
          break;
        }
      if (!duplicate) kept.push_back(&p);
    }
    kept_count = kept.size();
  }
  state.counters["kept"] = static_cast<double>(kept_count);
}
BENCHMARK(BM_PairwiseTenMinuteTake)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(1);

}  // namespace

BENCHMARK_MAIN();
