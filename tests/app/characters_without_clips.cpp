// Characters without clips, as a user runs `tangible` on them (issue 26): a humanoid without clips (the
// generated VRM avatars; corpus humanoids with their clips stripped) is recognised (`info --json`), reduces
// with no flag on the built-in humanoid library (one line says so), records a simulated take that passes the
// Khronos validator, into a .vrm that stays a VRM and as VRM Animation (.vrma); a non-humanoid without clips
// gets one clear line naming --poses FILE and the Pose tab; `--poses OTHER.glb` maps another humanoid's
// clips.
#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>

#include "io/gltf_builder.h"
#include "io/gltf_document.h"
#include "io/gltf_validator_support.h"
#include "io/gltf_write.h"
#include "record_support.h"

using namespace tangible;
using nlohmann::json;

namespace {

// `file` written to `out` without its animations (everything else kept as it is).
void write_without_clips(const std::filesystem::path& file, const std::filesystem::path& out) {
  auto doc = io::load_gltf_document(file.string());
  REQUIRE(doc);
  auto built = io::gltf_builder_from_document(*doc);
  REQUIRE(built);
  built->doc.erase("animations");
  REQUIRE(io::write_gltf(*built, out.string()));
}

json info_json_of(const std::filesystem::path& file) {
  const test::Run r = test::run_tangible("info --json " + test::quote(file) + " 2>/dev/null");
  INFO(r.output);
  REQUIRE(r.status == 0);
  return json::parse(r.output);
}

int count_lines_with(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

const std::vector<std::string> kRequiredHumanBones = {
    "hips",         "spine",         "head",          "leftUpperLeg",  "leftLowerLeg",
    "leftFoot",     "rightUpperLeg", "rightLowerLeg", "rightFoot",     "leftUpperArm",
    "leftLowerArm", "leftHand",      "rightUpperArm", "rightLowerArm", "rightHand"};

// `sources`: the map's source, one of these ("vrm1", "vrm0", "names", "topology").
void check_humanoid_json(const json& info, const std::set<std::string>& sources) {
  INFO(info.dump());
  REQUIRE(info.contains("humanoid"));
  CHECK(sources.count(info["humanoid"]["source"].get<std::string>()) == 1);
  const json& bones = info["humanoid"]["bones"];
  CHECK(bones.size() >= 15);
  for (const std::string& b : kRequiredHumanBones) CHECK(bones.contains(b));
  CHECK(info["humanoid"]["missing_required"].empty());
  CHECK(info["clips"].empty());
  CHECK(info["default_poses"] == "library");
}

// Reduce (no --poses), then record a simulated take into `take` (.glb, .vrm or .vrma). Returns the output of
// reduce.
std::string reduce_and_record(const std::filesystem::path& rig, const std::filesystem::path& dir,
                              const std::vector<std::filesystem::path>& takes) {
  const auto plan = dir / "plan.json";
  const test::Run reduced =
      test::run_tangible("reduce " + test::quote(rig) + " -o " + test::quote(plan) + " --quiet");
  INFO(reduced.output);
  REQUIRE(reduced.status == 0);
  REQUIRE(std::filesystem::exists(plan));
  for (const auto& take : takes) {
    const test::Run rec = test::run_tangible("record " + test::quote(rig) + " --plan " + test::quote(plan) +
                                             " --simulate --seconds 6 -o " + test::quote(take));
    INFO(rec.output);
    REQUIRE(rec.status == 0);
    REQUIRE(std::filesystem::exists(take));
    test::check_gltf_validator_clean(take);
  }
  return reduced.output;
}

void check_vrma(const std::filesystem::path& file) {
  auto doc = io::load_gltf_document(file.string());
  REQUIRE(doc);
  const json& j = doc->json;
  INFO(j.dump().substr(0, 2000));
  REQUIRE(j.contains("extensions"));
  REQUIRE(j["extensions"].contains("VRMC_vrm_animation"));
  const json& bones = j["extensions"]["VRMC_vrm_animation"]["humanoid"]["humanBones"];
  CHECK(bones.size() >= 15);
  CHECK(bones.contains("hips"));
  REQUIRE(j["animations"].size() == 1);
  std::set<int> rotated;
  for (const json& c : j["animations"][0]["channels"])
    if (c["target"]["path"] == "rotation") rotated.insert(c["target"]["node"].get<int>());
  CHECK(rotated.size() >= 15);
  CHECK(rotated.count(bones["hips"]["node"].get<int>()) == 1);
}

}  // namespace

TEST_CASE("a non-humanoid without clips gets one line naming --poses FILE and the Pose tab",
          "[app][humanoid]") {
  const auto dir = test::scratch_dir("no_clips_horse");
  const auto horse = dir / "horse-no-clips.glb";
  write_without_clips(test::source_dir() / "assets/horse.glb", horse);
  const json info = info_json_of(horse);
  CHECK(info["humanoid"]["source"] == "none");
  CHECK(info["humanoid"]["bones"].empty());
  CHECK(info["default_poses"] == "none");
  const test::Run r =
      test::run_tangible("reduce " + test::quote(horse) + " -o " + test::quote(dir / "plan.json"));
  INFO(r.output);
  CHECK(r.status != 0);
  CHECK(r.output ==
        "tangible reduce: horse-no-clips.glb has no clips and is not a humanoid: give it sample poses with "
        "--poses "
        "FILE (a glTF file with clips for the same skeleton) or pose it by hand in the window's Pose tab\n");
  CHECK_FALSE(std::filesystem::exists(dir / "plan.json"));
  // The library is for humanoids only.
  const test::Run lib = test::run_tangible("reduce " + test::quote(horse) + " --poses library -o " +
                                           test::quote(dir / "plan.json"));
  CHECK(lib.status != 0);
  CHECK(count_lines_with(lib.output, "is not a humanoid") == 1);
  // Its own clips, from the original file, map by joint name.
  const test::Run own = test::run_tangible("reduce " + test::quote(horse) + " --quiet --poses " +
                                           test::quote(test::source_dir() / "assets/horse.glb") + " -o " +
                                           test::quote(dir / "plan.json"));
  INFO(own.output);
  CHECK(own.status == 0);
  CHECK(count_lines_with(own.output, "sample poses from the clips of horse.glb (mapped by joint name)") == 1);
}

TEST_CASE(
    "the VRM avatars: info gives the humanoid map, reduce uses the library, takes export as .glb, .vrm and "
    ".vrma",
    "[app][humanoid][vrm][validator]") {
  for (const char* name : {"dancer_vrm1", "dancer_vrm0"}) {
    INFO(name);
    const auto rig = test::source_dir() / "assets" / (std::string(name) + ".vrm");
    check_humanoid_json(info_json_of(rig), {std::string(name) == "dancer_vrm0" ? "vrm0" : "vrm1"});
    const test::Run text = test::run_tangible("info " + test::quote(rig));
    CHECK(count_lines_with(text.output, "humanoid      VRM") == 1);
    CHECK(count_lines_with(text.output, "none in the file: the built-in humanoid library is used") == 1);
    const auto dir = test::scratch_dir(std::string("no_clips_") + name);
    const std::string out =
        reduce_and_record(rig, dir, {dir / "take.glb", dir / "take.vrm", dir / "take.vrma"});
    CHECK(count_lines_with(out, "tangible reduce: " + std::string(name) + ".vrm has no clips: ") == 1);
    CHECK(
        count_lines_with(
            out, "sample poses from the built-in humanoid library (--poses FILE for another file's clips)") ==
        1);
    check_vrma(dir / "take.vrma");
    // The take in the .vrm: still a VRM, with the avatar's humanoid map.
    const json back = info_json_of(dir / "take.vrm");
    CHECK(back["humanoid"]["source"] == (std::string(name) == "dancer_vrm0" ? "vrm0" : "vrm1"));
    CHECK(back["clips"].size() == 1);
  }
}

TEST_CASE("corpus humanoids with their clips stripped are recognised and design a device from the library",
          "[app][humanoid][corpus][validator]") {
  TANGIBLE_REQUIRE_CORPUS();
  for (const char* name : {"RobotExpressive", "RiggedFigure"}) {
    INFO(name);
    const auto dir = test::scratch_dir(std::string("no_clips_") + name);
    const auto rig = dir / (std::string(name) + "-no-clips.glb");
    write_without_clips(test::corpus_dir() / name / (std::string(name) + ".glb"), rig);
    check_humanoid_json(info_json_of(rig), {"names", "topology"});
    const std::string out = reduce_and_record(rig, dir, {dir / "take.glb", dir / "take.vrma"});
    CHECK(count_lines_with(out, "has no clips: ") == 1);
    check_vrma(dir / "take.vrma");
  }
}

TEST_CASE(
    "reduce --poses OTHER.glb: the dancer's clips retargeted onto RobotExpressive through the humanoid maps",
    "[app][humanoid][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  const auto dir = test::scratch_dir("poses_other_file");
  const auto robot = test::corpus_dir() / "RobotExpressive/RobotExpressive.glb";
  const auto dancer = test::source_dir() / "assets/dancer.glb";
  const test::Run r = test::run_tangible("reduce " + test::quote(robot) + " --quiet --poses " +
                                         test::quote(dancer) + " -o " + test::quote(dir / "plan.json"));
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(count_lines_with(r.output, "RobotExpressive.glb: ") == 1);
  CHECK(count_lines_with(
            r.output, "sample poses from the clips of dancer.glb (retargeted through the humanoid maps)") ==
        1);
  // The plan made from the dancer's poses drives the robot: pose-eval over the same poses.
  const test::Run e =
      test::run_tangible("pose-eval " + test::quote(robot) + " " + test::quote(dir / "plan.json") +
                         " --json --poses " + test::quote(dancer));
  INFO(e.output);
  CHECK(e.status == 0);
  // A file whose skeleton neither matches nor is a humanoid cannot lend its clips to a humanoid.
  const test::Run bad = test::run_tangible("reduce " + test::quote(robot) + " --poses " +
                                           test::quote(test::source_dir() / "assets/horse.glb") + " -o " +
                                           test::quote(dir / "plan2.json"));
  CHECK(bad.status != 0);
  CHECK(count_lines_with(bad.output, "horse.glb is not a humanoid, so its poses cannot be mapped") == 1);
}

TEST_CASE("tangible pipeline on a VRM avatar without clips: one line about the library, a clean take",
          "[app][humanoid][vrm][validator]") {
  const auto dir = test::scratch_dir("no_clips_pipeline");
  const auto rig = test::source_dir() / "assets/dancer_vrm1.vrm";
  const test::Run r =
      test::run_tangible("pipeline " + test::quote(rig) + " --out " + test::quote(dir / "out"));
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(count_lines_with(r.output, "has no clips: ") == 1);
  CHECK(count_lines_with(r.output, "tangible pipeline: dancer_vrm1.vrm has no clips: ") == 1);
  const auto take = dir / "out/dancer_vrm1-take.glb";
  REQUIRE(std::filesystem::exists(take));
  test::check_gltf_validator_clean(take);
}
