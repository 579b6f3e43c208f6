// `tangible record --free-joints`: a simulated joint plugged beside the plan drives the demo face's blend
// shapes through the morph mapping; the take holds the weights (keyed only at that joint's genuine DATA
// messages), passes the validator and reads back as a weights clip that reaches each expression.
#include <algorithm>
#include <regex>

#include "blender_support.h"
#include "core/rig/morphing.h"
#include "io/gltf_import.h"
#include "io/gltf_validator_support.h"
#include "record_support.h"

using namespace tangible;

TEST_CASE("record --free-joints: refused on a character without blend shapes", "[record][morph]") {
  REQUIRE(std::filesystem::exists(test::tangible_exe()));
  const auto dir = test::scratch_dir("record_free_bad");
  const auto dragon = test::source_dir() / "assets/dragon.glb";
  const auto plan = dir / "dragon.plan.json";
  REQUIRE(test::run_tangible("reduce " + test::quote(dragon) + " --max-samples 6 -q -o " + test::quote(plan)).status == 0);
  const auto r = test::run_tangible("record " + test::quote(dragon) + " --plan " + test::quote(plan) +
                                    " --simulate --free-joints 1 --seconds 1 -o " + test::quote(dir / "x.glb"));
  CHECK(r.status != 0);
  CHECK(r.output.find("has no blend shapes for the free joints to drive") != std::string::npos);
}

TEST_CASE("record --free-joints: a simulated free joint drives the face's four expressions",
          "[record][morph]") {
  const auto face = test::source_dir() / "assets/face.glb";
  REQUIRE(std::filesystem::exists(face));
  const auto dir = test::scratch_dir("record_free_face");
  const auto plan = dir / "face.plan.json";
  auto reduce = test::run_tangible("reduce " + test::quote(face) + " -q -o " + test::quote(plan));
  INFO(reduce.output);
  REQUIRE(reduce.status == 0);
  int clean_keys = 0;  // weights keys of the take over the clean link
  for (const std::string faults : {"", "corrupt=1%,drop=1%"}) {
    INFO("faults: " << faults);
    const auto out = dir / (faults.empty() ? "clean.glb" : "lossy.glb");
    // The free joint's cycle (hw/motion.h): neutral, bend a +45, bend a -45, twist 45, bend b +45, 2 s each.
    auto rec = test::run_tangible("record " + test::quote(face) + " --plan " + test::quote(plan) +
                                  " --simulate --free-joints 1 --seconds 10 --seconds-per-sample 2 --reduce 0" +
                                  (faults.empty() ? "" : " --faults " + faults) + " --take-name Face -o " +
                                  test::quote(out));
    INFO(rec.output);
    REQUIRE(rec.status == 0);
    std::smatch m;
    const std::regex line("blend shapes: ([0-9]+) weights keys from ([0-9]+) DATA messages of free joint F1");
    REQUIRE(std::regex_search(rec.output, m, line));
    const int keys = std::stoi(m[1]), messages = std::stoi(m[2]);
    CHECK(keys <= messages);       // every weights key is a distinct DATA message of F1
    CHECK(keys >= messages - 2);   // and every message that arrived is one (the first may precede the take)
    CHECK(messages >= (faults.empty() ? 495 : 200));  // 50 Hz for 10 s; about half lost on the lossy link
    if (test::have_gltf_validator()) CHECK(test::validate_gltf_file(out).errors == 0);

    auto back = io::import_gltf(out.string());
    REQUIRE(back.ok());
    const Clip* take = nullptr;
    for (const Clip& c : back->clips)
      if (c.name == "Face") take = &c;
    REQUIRE(take != nullptr);
    REQUIRE(take->weight_tracks.size() == 1);
    // Each expression reaches full weight while the joint holds its angle, and all rest near 0 at neutral.
    const int channels = back->mesh.morph_channel_count();
    REQUIRE(channels == 4);
    std::vector<float> peak(channels, 0.0f), w;
    for (double t = 0; t <= take->duration; t += 0.01) {
      sample_clip_weights(back->mesh.morphs, *take, t, w);
      for (int c = 0; c < channels; ++c) peak[c] = std::max(peak[c], w[c]);
    }
    for (int c = 0; c < channels; ++c) {
      INFO("channel " << c << " (" << back->mesh.morphs[0].targets[c].name << ") peak " << peak[c]);
      CHECK(peak[c] > 0.95f);
    }
    if (faults.empty()) clean_keys = keys;
  }
  // Blender imports the take's weights as shape-key animation: the four shape keys, each animated by a
  // curve with one keyframe per weights key of the take.
  if (!test::have_blender()) {
    TANGIBLE_SKIP("blender is not installed (Debian package blender 3.4 + python3-numpy)");
  }
  const test::BlenderRun run = test::run_blender_script(dir, R"PY(
path, expected = sys.argv[sys.argv.index("--") + 1], int(sys.argv[sys.argv.index("--") + 2])
bpy.ops.import_scene.gltf(filepath=path)
keys = sorted(kb.name for k in bpy.data.shape_keys for kb in k.key_blocks if kb.name != "Basis")
print("shape keys:", keys)
if keys != sorted(["smile", "frown", "mouth open", "brows up"]):
  sys.exit("shape keys %s" % keys)
curves = {fc.data_path: len(fc.keyframe_points) for a in bpy.data.actions if a.name.startswith("Face")
        for fc in a.fcurves if fc.data_path.startswith("key_blocks[")}
print("shape-key curves:", curves)
if len(curves) != 4 or set(curves.values()) != {expected}:
  sys.exit("expected 4 shape-key curves of %d keyframes, got %s" % (expected, curves))
print("BLENDER-OK")
)PY",
                                                          test::quote(dir / "clean.glb") + " " + std::to_string(clean_keys));
  INFO(run.output);
  CHECK(run.status == 0);
  CHECK(run.output.find("BLENDER-OK") != std::string::npos);
}

TEST_CASE("record --free-joints without a plan: a character with only blend shapes", "[record][morph][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  const auto cube = test::corpus_dir() / "bad-inputs/AnimatedMorphCube_noskin/AnimatedMorphCube.glb";
  const auto dir = test::scratch_dir("record_free_cube");
  // A character with bones still needs its plan.
  const auto dragon = test::source_dir() / "assets/dragon.glb";
  auto bones = test::run_tangible("record " + test::quote(dragon) + " --simulate --free-joints 1 --seconds 1 -o " +
                                  test::quote(dir / "d.glb"));
  CHECK(bones.status != 0);
  const auto out = dir / "cube.glb";
  auto rec = test::run_tangible("record " + test::quote(cube) + " --simulate --free-joints 1 --seconds 10 "
                                "--reduce 0 --take-name Cube -o " + test::quote(out));
  INFO(rec.output);
  REQUIRE(rec.status == 0);
  std::smatch m;
  const std::regex line("blend shapes: ([0-9]+) weights keys from ([0-9]+) DATA messages of free joint F1");
  REQUIRE(std::regex_search(rec.output, m, line));
  CHECK(std::stoi(m[1]) >= 495);
  CHECK(std::stoi(m[1]) <= std::stoi(m[2]));
  if (test::have_gltf_validator()) CHECK(test::validate_gltf_file(out).errors == 0);
  auto back = io::import_gltf(out.string());
  REQUIRE(back.ok());
  CHECK(back->report.morph_only);
  const Clip* take = nullptr;
  for (const Clip& c : back->clips)
    if (c.name == "Cube") take = &c;
  REQUIRE(take != nullptr);
  std::vector<float> peak(2, 0.0f), w;
  for (double t = 0; t <= take->duration; t += 0.01) {
    sample_clip_weights(back->mesh.morphs, *take, t, w);
    for (int c = 0; c < 2; ++c) peak[c] = std::max(peak[c], w[c]);
  }
  CHECK(peak[0] > 0.95f);  // bend a +45
  CHECK(peak[1] > 0.95f);  // bend a -45
}
