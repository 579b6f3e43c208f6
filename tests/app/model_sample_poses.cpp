// Where the sample poses come from (app/model/sample_pose_choice.h, Inspect's "Sample poses from"): refused
// choices first (they keep the poses there were), then each source's poses and line.
#include "app/model/sample_pose_choice.h"
#include "io/gltf_import.h"
#include "test_support.h"

using namespace tangible;
using namespace tangible::app;

namespace {

Rig model_rig(const char* asset) {
  auto rig = io::import_gltf((test::source_dir() / "assets" / asset).string());
  REQUIRE(rig.ok());
  return std::move(rig.value());
}

}  // namespace

TEST_CASE("sample pose choice: refused choices keep the poses and name why", "[app][model][humanoid]") {
  CHECK_FALSE(sample_pose_kind_from_name("dance").has_value());
  CHECK(sample_pose_kind_from_name("file") == SamplePoseKind::kFile);
  // The scorpion stripped of its clips: not a humanoid.
  Rig scorpion = model_rig("scorpion.glb");
  REQUIRE_FALSE(scorpion.humanoid.is_humanoid());
  scorpion.clips.clear();
  scorpion.samples.clear();
  CHECK(default_sample_pose_choice(scorpion).kind == SamplePoseKind::kClips);
  auto hint = apply_sample_pose_choice(scorpion, {}, {SamplePoseKind::kClips, ""});
  REQUIRE(hint.ok());
  CHECK(hint.value() == kNoClipsHint);
  auto library = apply_sample_pose_choice(scorpion, {}, {SamplePoseKind::kLibrary, ""});
  REQUIRE_FALSE(library.ok());
  CHECK_THAT(library.error(), Catch::Contains("scorpion.glb is not a humanoid"));
  CHECK(scorpion.samples.empty());
  CHECK_THAT(apply_sample_pose_choice(scorpion, {}, {SamplePoseKind::kFile, ""}).error(),
             Catch::Contains("no file chosen"));
  const std::string dancer = (test::source_dir() / "assets/dancer.glb").string();
  auto mismatch = apply_sample_pose_choice(scorpion, {}, {SamplePoseKind::kFile, dancer});
  REQUIRE_FALSE(mismatch.ok());
  CHECK_THAT(mismatch.error(), Catch::Contains("dancer.glb") && Catch::Contains("cannot be mapped"));
  CHECK(scorpion.samples.empty());
  // A clip-less humanoid given a file without clips keeps its library poses.
  Rig avatar = model_rig("dancer_vrm1.vrm");
  REQUIRE(apply_sample_pose_choice(avatar, {}, {SamplePoseKind::kLibrary, ""}).ok());
  const size_t library_poses = avatar.samples.size();
  const std::string vrm0 = (test::source_dir() / "assets/dancer_vrm0.vrm").string();
  auto no_clips = apply_sample_pose_choice(avatar, {}, {SamplePoseKind::kFile, vrm0});
  REQUIRE_FALSE(no_clips.ok());
  CHECK_THAT(no_clips.error(), Catch::Contains("dancer_vrm0.vrm has no clips"));
  CHECK(avatar.samples.size() == library_poses);
}

TEST_CASE("sample pose choice: clips, the library and another file's clips, each saying how many from where",
          "[app][model][humanoid]") {
  Rig avatar = model_rig("dancer_vrm1.vrm");
  REQUIRE(avatar.clips.empty());
  CHECK(default_sample_pose_choice(avatar).kind == SamplePoseKind::kLibrary);
  auto library = apply_sample_pose_choice(avatar, {}, {SamplePoseKind::kLibrary, ""});
  REQUIRE(library.ok());
  CHECK(avatar.samples.size() >= 40);
  CHECK(library.value() ==
        std::to_string(avatar.samples.size()) + " sample poses from the built-in humanoid library");
  const std::string dancer = (test::source_dir() / "assets/dancer.glb").string();
  auto file = apply_sample_pose_choice(avatar, {}, {SamplePoseKind::kFile, dancer});
  REQUIRE(file.ok());
  CHECK(avatar.samples.size() == 24);
  CHECK_THAT(file.value(), Catch::StartsWith("24 sample poses from the clips of dancer.glb ("));
  // Back to its own clips: none, and the line for a humanoid without clips still says what it has.
  auto clips = apply_sample_pose_choice(avatar, {}, {SamplePoseKind::kClips, ""});
  REQUIRE(clips.ok());
  CHECK(avatar.samples.empty());
  // A character with clips: its own poses by default, the library on request, and back.
  Rig dancer_rig = model_rig("dancer.glb");
  const std::vector<SamplePose> own = dancer_rig.samples;
  CHECK(default_sample_pose_choice(dancer_rig).kind == SamplePoseKind::kClips);
  REQUIRE(apply_sample_pose_choice(dancer_rig, own, {SamplePoseKind::kLibrary, ""}).ok());
  CHECK(dancer_rig.samples.size() >= 40);
  CHECK(dancer_rig.samples.front().clip == -1);
  auto back = apply_sample_pose_choice(dancer_rig, own, {SamplePoseKind::kClips, ""});
  REQUIRE(back.ok());
  CHECK(dancer_rig.samples.size() == own.size());
  CHECK_THAT(back.value(), Catch::StartsWith(std::to_string(own.size()) + " sample poses from this file's "));
}
