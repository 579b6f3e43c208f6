#include "io/gltf_animation_export.h"

#include <cmath>
#include <numbers>

#include "core/rig/clip_sampling.h"
#include "core/rig/transform.h"
#include "gltf_validator_support.h"
#include "io/gltf_import.h"
#include "test_support.h"

using namespace tangible;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A smooth synthetic take: every joint swings about a per-joint axis around its default rotation.
Take wave_take(const Skeleton& s, const std::string& name, int keys, double rate, double amplitude_deg) {
  Take t;
  t.name = name;
  const std::vector<int> roots = s.roots();
  for (int k = 0; k < keys; ++k) {
    TakeKey key;
    key.time = k / rate;
    for (int j = 0; j < s.joint_count(); ++j) {
      const Eigen::Vector3d axis = Eigen::Vector3d(std::sin(j + 1.0), std::cos(2.0 * j), 0.5).normalized();
      const double a = amplitude_deg * kDeg * std::sin(2.0 * key.time + 0.3 * j);
      key.rotations.push_back(s.default_local[j].rotation * Eigen::Quaterniond(Eigen::AngleAxisd(a, axis)));
    }
    for (int r : roots)
      key.root_translations.push_back(s.default_local[r].translation + Eigen::Vector3d(0.01 * k, 0, 0));
    t.keys.push_back(std::move(key));
  }
  return t;
}

const Clip* find_clip(const Rig& rig, const std::string& name) {
  for (const Clip& c : rig.clips)
    if (c.name == name) return &c;
  return nullptr;
}

// Largest angle (degrees) between the take and the re-imported clip, over all joints and key times.
double max_take_error(const Rig& back, const Clip& clip, const Take& take) {
  double worst = 0;
  for (const TakeKey& key : take.keys) {
    const Pose p = sample_clip(back.skeleton, clip, key.time);
    for (int j = 0; j < back.skeleton.joint_count(); ++j)
      worst = std::max(worst, quat_angle(p.local[j].rotation, key.rotations[j]) / kDeg);
  }
  return worst;
}

}  // namespace

TEST_CASE("animation export rejects bad input", "[gltf_animation_export]") {
  TANGIBLE_REQUIRE_CORPUS();
  auto rig = io::import_gltf((test::corpus_dir() / "RiggedSimple/RiggedSimple.glb").string());
  REQUIRE(rig.ok());
  const auto dir = test::scratch_dir("anim_export_bad");
  Take t = wave_take(rig->skeleton, "t", 3, 10, 10);
  CHECK_FALSE(io::export_gltf_with_takes(*rig, {t}, (dir / "x.fbx").string()).ok());
  Take wrong = t;
  wrong.keys[1].rotations.pop_back();
  auto r = io::export_gltf_with_takes(*rig, {wrong}, (dir / "x.glb").string());
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().find("take 't' key 1") != std::string::npos);
  Take backwards = t;
  backwards.keys[2].time = 0;
  CHECK_FALSE(io::export_gltf_with_takes(*rig, {backwards}, (dir / "x.glb").string()).ok());
  Rig missing = *rig;
  missing.source_path = (dir / "nope.glb").string();
  CHECK_FALSE(io::export_gltf_with_takes(missing, {t}, (dir / "x.glb").string()).ok());
  CHECK_FALSE(io::export_gltf_with_takes(*rig, {t}, (dir / "no/such/dir/x.glb").string()).ok());
}

TEST_CASE("takes are added to the original file's content, valid and faithful",
          "[gltf_animation_export][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  const auto dir = test::scratch_dir("anim_export");
  for (const char* file : {"KhronosFox/Fox.glb", "QuaterniusHorse/Horse.glb",
                           "RobotExpressive/RobotExpressive.glb", "RiggedSimple/RiggedSimple.glb"}) {
    for (const char* ext : {".glb", ".gltf"}) {
      INFO(file << " -> " << ext);
      auto rig = io::import_gltf((test::corpus_dir() / file).string());
      REQUIRE(rig.ok());
      const Take a = wave_take(rig->skeleton, "Walk", 100, 50, 40);       // "Walk" clashes with Fox's clip
      const Take b = wave_take(rig->skeleton, "second take", 1, 50, 10);  // a single key is allowed
      const auto out = dir / (std::filesystem::path(file).stem().string() + ext);
      auto rep = io::export_gltf_with_takes(*rig, {a, b}, out.string());
      REQUIRE(rep.ok());
      CHECK(rep->original_animations == static_cast<int>(rig->clips.size()));
      CHECK(rep->keys_written == rep->keys_recorded);

      if (test::have_gltf_validator()) {
        // Adding takes introduces no error: the count is the original's (0 for Fox; Horse and RobotExpressive
        // carry their own: a skin.skeleton that is not a common root, unnormalised weights).
        const auto original = test::validate_gltf_file(test::corpus_dir() / file);
        const auto v = test::validate_gltf_file(out);
        INFO(v.output);
        CHECK(v.errors == original.errors);
        if (std::string(file) == "KhronosFox/Fox.glb") CHECK(v.errors == 0);
      } else {
        FAIL("tests/validator/node_modules/gltf-validator is absent (./build.sh test installs it)");
      }

      auto back = io::import_gltf(out.string());
      REQUIRE(back.ok());
      REQUIRE(back->skeleton.joint_count() == rig->skeleton.joint_count());
      CHECK(back->clips.size() == rig->clips.size() + 2);
      for (const Clip& c : rig->clips) CHECK(find_clip(*back, c.name) != nullptr);  // originals kept
      CHECK(back->mesh.triangle_count() == rig->mesh.triangle_count());
      const Clip* ca = find_clip(*back, rep->animation_names[0]);
      REQUIRE(ca != nullptr);
      CHECK(max_take_error(*back, *ca, a) < 0.01);
      const Clip* cb = find_clip(*back, "second take");
      REQUIRE(cb != nullptr);
      CHECK(max_take_error(*back, *cb, b) < 0.01);
      for (const Track& tr : ca->tracks) CHECK(tr.interpolation == Interpolation::kLinear);
    }
  }
}

TEST_CASE("keyframe reduction keeps the stated tolerance", "[gltf_animation_export][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  auto rig = io::import_gltf((test::corpus_dir() / "QuaterniusDragon/Dragon.glb").string());
  REQUIRE(rig.ok());
  const auto dir = test::scratch_dir("anim_export_reduce");
  const Take a = wave_take(rig->skeleton, "swing", 250, 50, 30);
  io::AnimationExportOptions opt;
  opt.reduction_tolerance_degrees = 0.5;
  auto rep = io::export_gltf_with_takes(*rig, {a}, (dir / "d.glb").string(), opt);
  REQUIRE(rep.ok());
  CHECK(rep->keys_written < rep->keys_recorded / 3);
  CHECK(rep->max_rotation_error_degrees <= 0.5);
  CHECK(rep->max_rotation_error_degrees > 0.0);
  auto back = io::import_gltf((dir / "d.glb").string());
  REQUIRE(back.ok());
  const Clip* c = find_clip(*back, "swing");
  REQUIRE(c != nullptr);
  CHECK(max_take_error(*back, *c, a) <= 0.5 + 0.01);
  if (test::have_gltf_validator()) CHECK(test::validate_gltf_file(dir / "d.glb").errors == 0);
}
