// Takes with blend-shape weights (core/live/recorder.h TakeKey::weights) exported as glTF weights channels:
// refused when a key's weights do not match the character, validator-clean, read back as weight tracks, and
// imported by Blender as shape-key animation.
#include <cmath>

#include "blender_support.h"
#include "core/live/recorder.h"
#include "core/rig/morphing.h"
#include "gltf_morph_rig.h"
#include "gltf_validator_support.h"
#include "io/gltf_animation_export.h"
#include "io/gltf_import.h"
#include "test_support.h"

using namespace tangible;

namespace {

// `keys` full keys at `rate` Hz holding the rig's default pose and weights that sweep every channel.
Take face_take(const Rig& rig, const std::string& name, int keys, double rate) {
  Take t;
  t.name = name;
  const int channels = rig.mesh.morph_channel_count();
  for (int k = 0; k < keys; ++k) {
    TakeKey key;
    key.time = k / rate;
    for (const Trs& trs : rig.skeleton.default_local) key.rotations.push_back(trs.rotation);
    for (int r : rig.skeleton.roots()) key.root_translations.push_back(rig.skeleton.default_local[r].translation);
    for (int m = 0; m < channels; ++m)
      key.weights.push_back(static_cast<float>(0.5 + 0.5 * std::sin(3.0 * key.time + m)));
    t.keys.push_back(std::move(key));
  }
  return t;
}

}  // namespace

TEST_CASE("take export: keys whose weights do not match the character are refused", "[gltf_animation_export][morph]") {
  const Rig rig = test::make_morph_rig();
  const auto dir = test::scratch_dir("morph_take_bad");
  Take t = face_take(rig, "t", 3, 10);
  t.keys[1].weights.pop_back();
  auto r = io::export_gltf_with_takes(rig, {t}, (dir / "x.glb").string());
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.error(), Catch::Contains("take 't' key 1: 4 morph weights, the character has 5"));
  Take none = face_take(rig, "n", 2, 10);
  none.keys[0].partial = true;
  none.keys[0].rotations.clear();
  none.keys[0].root_translations.clear();
  none.keys[0].weights.clear();
  CHECK_FALSE(io::export_gltf_with_takes(rig, {none}, (dir / "y.glb").string()).ok());  // a key of no channel
}

TEST_CASE("take export: weights channels, one per morph group, read back as the take's weights",
          "[gltf_animation_export][morph]") {
  const Rig rig = test::make_morph_rig();
  const auto dir = test::scratch_dir("morph_take");
  const auto out = dir / "face.glb";
  const Take take = face_take(rig, "Face", 50, 50);
  io::AnimationExportOptions every;
  every.reduction_tolerance_degrees = 0;
  auto rep = io::export_gltf_with_takes(rig, {take}, out.string(), every);
  REQUIRE(rep.ok());
  if (test::have_gltf_validator()) {
    const auto v = test::validate_gltf_file(out);
    INFO(v.output);
    CHECK(v.errors == 0);
  }
  auto back = io::import_gltf(out.string());
  REQUIRE(back.ok());
  REQUIRE(back->mesh.morph_channel_count() == 5);
  const Clip* clip = nullptr;
  for (const Clip& c : back->clips)
    if (c.name == "Face") clip = &c;
  REQUIRE(clip != nullptr);
  CHECK(clip->weight_tracks.size() == 2);
  double worst = 0;
  std::vector<float> w;
  for (const TakeKey& k : take.keys) {
    sample_clip_weights(back->mesh.morphs, *clip, k.time, w);
    REQUIRE(w.size() == 5);
    for (int m = 0; m < 5; ++m) worst = std::max(worst, std::abs(double(w[m]) - k.weights[m]));
  }
  CHECK(worst < 1e-6);

  // The default reduction drops weights keys and keeps every weight within its bound at the recorded keys.
  const auto reduced = dir / "face-reduced.glb";
  io::AnimationExportOptions reduce;
  reduce.reduction_tolerance_degrees = kDefaultKeyToleranceDegrees;
  auto rr = io::export_gltf_with_takes(rig, {take}, reduced.string(), reduce);
  REQUIRE(rr.ok());
  CHECK(rr->keys_written < rep->keys_written);
  auto rb = io::import_gltf(reduced.string());
  REQUIRE(rb.ok());
  const Clip* rc = nullptr;
  for (const Clip& c : rb->clips)
    if (c.name == "Face") rc = &c;
  REQUIRE(rc != nullptr);
  worst = 0;
  for (const TakeKey& k : take.keys) {
    sample_clip_weights(rb->mesh.morphs, *rc, k.time, w);
    for (int m = 0; m < 5; ++m) worst = std::max(worst, std::abs(double(w[m]) - k.weights[m]));
  }
  CHECK(worst <= reduce.reduction_weight_tolerance + 1e-6);
}

TEST_CASE("Blender imports a take's weights as shape-key animation", "[gltf_animation_export][morph][blender]") {
  if (!test::have_blender()) {
    TANGIBLE_SKIP("blender is not installed (Debian package blender 3.4 + python3-numpy)");
  }
  const Rig rig = test::make_morph_rig();
  const auto dir = test::scratch_dir("morph_take_blender");
  const auto out = dir / "face.glb";
  io::AnimationExportOptions every;
  every.reduction_tolerance_degrees = 0;
  REQUIRE(io::export_gltf_with_takes(rig, {face_take(rig, "FaceTake", 40, 50)}, out.string(), every).ok());
  // Every shape key by name, and an action animating key_blocks["<name>"].value of each with 40 keyframes.
  const test::BlenderRun run = test::run_blender_script(dir, R"PY(
path, expected = sys.argv[sys.argv.index("--") + 1], int(sys.argv[sys.argv.index("--") + 2])
bpy.ops.import_scene.gltf(filepath=path)
keys = sorted(kb.name for k in bpy.data.shape_keys for kb in k.key_blocks if kb.name != "Basis")
print("shape keys:", keys)
if keys != sorted(["Smile", "Frown", "MouthOpen", "Curl", "Wag"]):
    sys.exit("shape keys %s" % keys)
curves = {}
for a in bpy.data.actions:
    if not a.name.startswith("FaceTake"):
        continue
    for fc in a.fcurves:
        if fc.data_path.startswith("key_blocks["):
            curves[fc.data_path] = len(fc.keyframe_points)
print("shape-key curves:", curves)
if len(curves) != 5 or set(curves.values()) != {expected}:
    sys.exit("expected 5 shape-key curves of %d keyframes, got %s" % (expected, curves))
print("BLENDER-OK")
)PY",
                                                          "'" + out.string() + "' 40");
  INFO(run.output);
  CHECK(run.status == 0);
  CHECK(run.output.find("BLENDER-OK") != std::string::npos);
}
