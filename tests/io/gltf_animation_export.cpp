#include "io/gltf_animation_export.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numbers>
#include <set>

#include "core/rig/clip_sampling.h"
#include "core/rig/transform.h"
#include "blender_support.h"
#include "gltf_validator_support.h"
#include "io/gltf_accessor.h"
#include "io/gltf_builder.h"
#include "io/gltf_document.h"
#include "io/gltf_import.h"
#include "io/gltf_write.h"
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

      // Horse's skin.skeleton is not a common root of its joints, RobotExpressive's weights do not sum to 1:
      // the export writes them repaired and says so; Fox and RiggedSimple need nothing.
      const bool broken_source = std::string(file) == "QuaterniusHorse/Horse.glb" ||
                                 std::string(file) == "RobotExpressive/RobotExpressive.glb";
      CHECK(rep->repairs.empty() == !broken_source);
      if (test::have_gltf_validator()) {
        const auto original = test::validate_gltf_file(test::corpus_dir() / file);
        const auto v = test::validate_gltf_file(out);
        INFO(v.output);
        CHECK((original.errors > 0) == broken_source);
        CHECK(v.errors == 0);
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

TEST_CASE("an export of a character that fails the validator passes it, saying what it repaired",
          "[gltf_animation_export][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  if (!test::have_gltf_validator()) {
    TANGIBLE_SKIP("tests/validator/node_modules/gltf-validator is absent (./build.sh test installs it)");
  }
  // RiggedSimple made to fail the ways downloaded characters do: every vertex's weights scaled by 0.8 and
  // one vertex with no weight at all (ACCESSOR_WEIGHTS_NON_NORMALIZED), skin.skeleton on a leaf joint
  // (SKIN_SKELETON_INVALID).
  const auto dir = test::scratch_dir("anim_export_repair");
  const auto good_path = test::corpus_dir() / "RiggedSimple/RiggedSimple.glb";
  auto doc = io::load_gltf_document(good_path.string());
  REQUIRE(doc.ok());
  auto broken = io::gltf_builder_from_document(*doc);
  REQUIRE(broken.ok());
  nlohmann::json& attributes = broken->doc["meshes"][0]["primitives"][0]["attributes"];
  auto weights = io::read_accessor(*doc, attributes["WEIGHTS_0"].get<int>(), "WEIGHTS_0");
  REQUIRE(weights.ok());
  std::vector<float> scaled(weights->values.begin(), weights->values.end());
  for (float& w : scaled) w *= 0.8f;
  std::fill(scaled.begin() + 4, scaled.begin() + 8, 0.0f);
  attributes["WEIGHTS_0"] = broken->add_float_accessor(scaled, 4, io::kGltfArrayBuffer, false);
  const std::vector<int> joints = broken->doc["skins"][0]["joints"].get<std::vector<int>>();
  broken->doc["skins"][0]["skeleton"] = joints.back();
  const auto broken_path = dir / "broken.glb";
  REQUIRE(io::write_gltf(*broken, broken_path.string()).ok());
  const auto before = test::validate_gltf_file(broken_path);
  INFO(before.output);
  CHECK(before.errors > 0);
  CHECK(before.output.find("ACCESSOR_WEIGHTS_NON_NORMALIZED") != std::string::npos);
  CHECK(before.output.find("SKIN_SKELETON_INVALID") != std::string::npos);

  auto rig = io::import_gltf(broken_path.string());
  REQUIRE(rig.ok());
  CHECK(rig->report.renormalised_weights > 0);
  const Take take = wave_take(rig->skeleton, "wave", 20, 50, 20);
  for (const char* ext : {".glb", ".gltf"}) {
    INFO(ext);
    const auto out = dir / (std::string("take") + ext);
    auto rep = io::export_gltf_with_takes(*rig, {take}, out.string());
    REQUIRE(rep.ok());
    REQUIRE(rep->repairs.size() == 2);
    CHECK(rep->repairs[0] == "meshes/0/primitives/0: skin weights of " + std::to_string(weights->count) +
                                 " vertices renormalised");
    CHECK(rep->repairs[1].find("skins/0: skeleton nodes/" + std::to_string(joints.back()) +
                               " is not a common root of the skin's joints; set to nodes/") == 0);
    const auto after = test::validate_gltf_file(out);
    INFO(after.output);
    CHECK(after.errors == 0);
    // What was written is what the importer made of the broken file; the original clip is kept.
    auto back = io::import_gltf(out.string());
    REQUIRE(back.ok());
    CHECK(back->report.renormalised_weights == 0);
    CHECK(back->clips.size() == rig->clips.size() + 1);
    REQUIRE(back->mesh.vertex_count() == rig->mesh.vertex_count());
    CHECK((back->mesh.weights - rig->mesh.weights).cwiseAbs().maxCoeff() < 1e-6);
    CHECK(back->mesh.joints == rig->mesh.joints);
  }
}

TEST_CASE("Blender imports a repaired export with its take", "[gltf_animation_export][corpus][blender]") {
  TANGIBLE_REQUIRE_CORPUS();
  if (!test::have_blender()) {
    TANGIBLE_SKIP("blender is not installed (Debian package blender 3.4 + python3-numpy)");
  }
  // RobotExpressive's own weights fail the validator; the export writes them renormalised.
  auto rig = io::import_gltf((test::corpus_dir() / "RobotExpressive/RobotExpressive.glb").string());
  REQUIRE(rig.ok());
  const auto dir = test::scratch_dir("anim_export_blender");
  const auto out = dir / "robot.glb";
  auto rep =
      io::export_gltf_with_takes(*rig, {wave_take(rig->skeleton, "BlenderTake", 40, 50, 20)}, out.string());
  REQUIRE(rep.ok());
  REQUIRE_FALSE(rep->repairs.empty());
  const test::BlenderRun run = test::run_blender_script(dir, R"PY(
path, expected = sys.argv[sys.argv.index("--") + 1], int(sys.argv[sys.argv.index("--") + 2])
bpy.ops.import_scene.gltf(filepath=path)
takes = [a for a in bpy.data.actions if a.name.startswith("BlenderTake")]
if not takes:
    sys.exit("no action named BlenderTake among %s" % [a.name for a in bpy.data.actions])
rot = [fc for fc in takes[0].fcurves if fc.data_path.endswith("rotation_quaternion")]
counts = sorted(set(len(fc.keyframe_points) for fc in rot))
print("actions:", len(bpy.data.actions), "rotation fcurves:", len(rot), "keyframe counts:", counts)
if not rot or counts != [expected]:
    sys.exit("expected %d keyframes on every rotation curve, got %s" % (expected, counts))
print("BLENDER-OK")
)PY",
                                                          "'" + out.string() + "' 40");
  INFO(run.output);
  CHECK(run.status == 0);
  CHECK(run.output.find("BLENDER-OK") != std::string::npos);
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

TEST_CASE("a take exported from a compressed source is written uncompressed and passes the validator",
          "[gltf_animation_export][gltf_compression][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  if (!test::have_gltf_validator()) {
    TANGIBLE_SKIP("tests/validator/node_modules/gltf-validator is absent (./build.sh test installs it)");
  }
  const auto dir = test::scratch_dir("anim_export_compressed");
  for (const char* file : {"CesiumMan_Draco/CesiumMan.gltf", "QuaterniusDragon_meshopt/Dragon.glb"}) {
    INFO(file);
    auto rig = io::import_gltf((test::corpus_dir() / "bad-inputs" / file).string());
    INFO((rig.ok() ? std::string("opened") : rig.error()));
    REQUIRE(rig.ok());
    const Take take = wave_take(rig->skeleton, "wave", 20, 50, 20);
    const auto out = dir / (std::filesystem::path(file).stem().string() + ".glb");
    auto rep = io::export_gltf_with_takes(*rig, {take}, out.string());
    INFO((rep.ok() ? std::string("exported") : rep.error()));
    REQUIRE(rep.ok());
    const auto v = test::validate_gltf_file(out);
    INFO(v.output);
    CHECK(v.errors == 0);
    auto written = io::load_gltf_document(out.string());
    REQUIRE(written.ok());
    CHECK_FALSE(written->compression.any());  // nothing left to decode
    for (const char* ext : {"KHR_draco_mesh_compression", "EXT_meshopt_compression"})
      CHECK(written->json.dump().find(ext) == std::string::npos);
    auto back = io::import_gltf(out.string());
    REQUIRE(back.ok());
    CHECK(back->clips.size() == rig->clips.size() + 1);
    REQUIRE(back->mesh.vertex_count() == rig->mesh.vertex_count());
    CHECK(back->mesh.triangle_count() == rig->mesh.triangle_count());
    CHECK((back->mesh.positions - rig->mesh.positions).cwiseAbs().maxCoeff() < 1e-6);
  }
}

TEST_CASE("channel keys are written per channel, each at its own times", "[gltf_animation_export][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  auto rig = io::import_gltf((test::corpus_dir() / "QuaterniusHorse/Horse.glb").string());
  REQUIRE(rig.ok());
  const Skeleton& s = rig->skeleton;
  const int J = s.joint_count();
  REQUIRE(J >= 3);
  const auto dir = test::scratch_dir("anim_export_channels");
  // Joint j keyed at its own times (20 keys, 20 ms apart, phase 7 ms * (j % 3)), joints 3 and up at one
  // shared grid with the roots, as a live take is.
  const Take wave = wave_take(s, "w", 1, 50, 20);
  Take take;
  take.name = "channels";
  take.joint_count = J;
  take.root_count = static_cast<int>(s.roots().size());
  auto rotation = [&](int j, double time) {
    const Eigen::Vector3d axis = Eigen::Vector3d(std::sin(j + 1.0), std::cos(2.0 * j), 0.5).normalized();
    return Eigen::Quaterniond(s.default_local[j].rotation *
                              Eigen::Quaterniond(Eigen::AngleAxisd(30 * kDeg * std::sin(3.0 * time + j), axis)));
  };
  std::map<double, TakeKey> by_time;
  for (int k = 0; k < 20; ++k) {
    for (int j = 0; j < 3; ++j) {
      const double time = 0.02 * k + 0.007 * j;
      TakeKey& key = by_time[time];
      key.time = time;
      key.partial = true;
      key.joints.push_back(j);
      key.rotations.push_back(rotation(j, time));
    }
    TakeKey& grid = by_time[0.02 * k];
    for (int j = 3; j < J; ++j) {
      grid.joints.push_back(j);
      grid.rotations.push_back(rotation(j, grid.time));
    }
    grid.root_translations = wave.keys[0].root_translations;
  }
  for (auto& [time, key] : by_time) take.keys.push_back(key);
  take.gaps.push_back({0.1, 0.25, {"J2"}});

  SECTION("invalid channel keys name the take and key") {
    Take bad = take;
    bad.keys[2].joints = {J};
    auto r = io::export_gltf_with_takes(*rig, {bad}, (dir / "bad.glb").string());
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().find("take 'channels' key 2: joint " + std::to_string(J) + " is out of range") !=
          std::string::npos);
    bad = take;
    bad.keys[1].rotations.clear();
    r = io::export_gltf_with_takes(*rig, {bad}, (dir / "bad.glb").string());
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().find("key 1: 0 rotations for 1 joints") != std::string::npos);
  }

  const auto out = dir / "channels.glb";
  auto rep = io::export_gltf_with_takes(*rig, {take}, out.string());
  REQUIRE(rep.ok());
  // 20 keys on every rotation channel and on the roots' translations.
  CHECK(rep->keys_recorded == 20 * (J + static_cast<long long>(s.roots().size())));
  CHECK(rep->keys_written == rep->keys_recorded);
  if (test::have_gltf_validator()) CHECK(test::validate_gltf_file(out).errors == 0);
  auto doc = io::load_gltf_document(out.string());
  REQUIRE(doc.ok());
  const nlohmann::json& anim = doc->json["animations"].back();
  CHECK(anim["extras"]["tangible_gaps"][0]["parts"][0] == "J2");
  std::set<int> inputs;
  for (const nlohmann::json& sampler : anim["samplers"]) {
    const nlohmann::json& input = doc->json["accessors"][sampler["input"].get<int>()];
    CHECK(input["count"] == 20);
    inputs.insert(sampler["input"].get<int>());
  }
  CHECK(inputs.size() == 3);  // joints 0, 1, 2 at their own times (joint 0's shared with the grid)
  auto back = io::import_gltf(out.string());
  REQUIRE(back.ok());
  const Clip* c = find_clip(*back, "channels");
  REQUIRE(c != nullptr);
  double worst = 0;
  for (const TakeKey& key : take.keys) {
    const Pose p = sample_clip(back->skeleton, *c, key.time);
    for (size_t i = 0; i < key.joints.size(); ++i)
      worst = std::max(worst, quat_angle(p.local[key.joints[i]].rotation, key.rotations[i]) / kDeg);
  }
  CHECK(worst < 0.01);

  // Reduction per channel keeps each channel within the tolerance at its own keys.
  io::AnimationExportOptions opt;
  opt.reduction_tolerance_degrees = 0.25;
  auto reduced = io::export_gltf_with_takes(*rig, {take}, (dir / "reduced.glb").string(), opt);
  REQUIRE(reduced.ok());
  CHECK(reduced->keys_written < reduced->keys_recorded);
  CHECK(reduced->max_rotation_error_degrees <= 0.25);
}
