// Where sample poses come from (io/sample_pose_source.h, `--poses SOURCE`): the refusals first (a
// non-humanoid without clips, the library on a non-humanoid, a missing file, a file without clips, a file
// that can be mapped neither by name nor through humanoid maps), then the default for a clip-less humanoid,
// another file by joint name, and another humanoid's clips retargeted across proportions: in a standing pose
// the feet stay on the target's ground.
#include "io/sample_pose_source.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/rig/forward_kinematics.h"
#include "io/gltf_import.h"
#include "test_support.h"

using namespace tangible;

namespace {

Rig source_test_rig(const std::filesystem::path& file, bool strip_clips) {
  auto rig = io::import_gltf(file.string());
  REQUIRE(rig);
  if (strip_clips) {
    rig->clips.clear();
    rig->samples.clear();
  }
  return std::move(*rig);
}

std::filesystem::path source_asset(const char* name) { return test::source_dir() / "assets" / name; }

// World height (y) of the lowest of a foot's joints (foot, toes when mapped) in a pose.
double source_foot_height(const Skeleton& s, const HumanoidMap& map, const Pose& pose, bool left) {
  Matrix4dVector world;
  forward_kinematics(s, pose, world);
  double h = INFINITY;
  const std::array<HumanBone, 2> bones = left ? std::array{HumanBone::kLeftFoot, HumanBone::kLeftToes}
                                              : std::array{HumanBone::kRightFoot, HumanBone::kRightToes};
  for (HumanBone b : bones)
    if (const int j = map.joint(b); j >= 0) h = std::min(h, world[j](1, 3));
  return h;
}

}  // namespace

TEST_CASE("sample pose sources: the refusals name the files and what to do", "[io][humanoid]") {
  Rig horse = source_test_rig(source_asset("horse.glb"), true);
  REQUIRE_FALSE(horse.humanoid.is_humanoid());
  auto r = io::apply_sample_pose_source(horse, "");
  REQUIRE_FALSE(r);
  CHECK(r.error() ==
        "horse.glb has no clips and is not a humanoid: give it sample poses with --poses FILE (a glTF "
        "file with clips for the same skeleton) or pose it by hand in the window's Pose tab");
  r = io::apply_sample_pose_source(horse, "library");
  REQUIRE_FALSE(r);
  CHECK(r.error().rfind("--poses library: horse.glb is not a humanoid", 0) == 0);
  r = io::apply_sample_pose_source(horse, "/no/such/file.glb");
  REQUIRE_FALSE(r);
  CHECK(r.error().rfind("--poses /no/such/file.glb: ", 0) == 0);
  const std::string vrm = source_asset("dancer_vrm1.vrm").string();
  r = io::apply_sample_pose_source(horse, vrm);
  REQUIRE_FALSE(r);
  CHECK(r.error() == "--poses " + vrm + ": dancer_vrm1.vrm has no clips to take sample poses from");
  Rig dancer = source_test_rig(source_asset("dancer_vrm1.vrm"), false);
  r = io::apply_sample_pose_source(dancer, source_asset("horse.glb").string());
  REQUIRE_FALSE(r);
  CHECK(r.error().find("horse.glb's skeleton does not match dancer_vrm1.vrm's") != std::string::npos);
  CHECK(r.error().find("horse.glb is not a humanoid, so its poses cannot be mapped") != std::string::npos);
  CHECK(horse.samples.empty());
}

TEST_CASE(
    "sample pose sources: own clips by default, the library for a clip-less humanoid, another file by name",
    "[io][humanoid]") {
  Rig with_clips = source_test_rig(source_asset("dancer.glb"), false);
  const size_t own = with_clips.samples.size();
  REQUIRE(own > 0);
  auto r = io::apply_sample_pose_source(with_clips, "");
  REQUIRE(r);
  CHECK(r->line.empty());
  CHECK(with_clips.samples.size() == own);

  Rig vrm = source_test_rig(source_asset("dancer_vrm1.vrm"), false);
  REQUIRE(vrm.samples.empty());
  r = io::apply_sample_pose_source(vrm, "");
  REQUIRE(r);
  CHECK(r->poses >= 40);
  CHECK(r->line ==
        "dancer_vrm1.vrm has no clips: " + std::to_string(r->poses) +
            " sample poses from the built-in humanoid library (--poses FILE for another file's clips)");
  REQUIRE(vrm.samples.size() == static_cast<size_t>(r->poses));
  for (size_t k = 0; k < vrm.samples.size(); ++k) {
    CHECK(vrm.samples[k].clip == -1);
    CHECK(vrm.samples[k].pose.local.size() == static_cast<size_t>(vrm.skeleton.joint_count()));
  }

  // The VRM avatar is the dancer without clips: the dancer's clips map onto it by joint name, rotations as
  // they are.
  Rig named = source_test_rig(source_asset("dancer_vrm1.vrm"), false);
  r = io::apply_sample_pose_source(named, source_asset("dancer.glb").string());
  REQUIRE(r);
  CHECK(r->line == "dancer_vrm1.vrm: " + std::to_string(own) +
                       " sample poses from the clips of dancer.glb (mapped by "
                       "joint name)");
  REQUIRE(named.samples.size() == own);
  double worst = 0;
  for (size_t k = 0; k < own; ++k)
    for (int j = 0; j < named.skeleton.joint_count(); ++j)
      worst = std::max(worst, named.samples[k].pose.local[j].rotation.angularDistance(
                                  with_clips.samples[k].pose.local[j].rotation));
  CHECK(worst < 1e-9);

  // The VRM 0.x avatar is the same dancer turned to face -Z: the names match but the bind frames do not, so
  // the clips go through the humanoid maps, and a pose keeps its world rotations turned with the body.
  Rig turned = source_test_rig(source_asset("dancer_vrm0.vrm"), false);
  r = io::apply_sample_pose_source(turned, source_asset("dancer.glb").string());
  REQUIRE(r);
  CHECK(r->line.find("(retargeted through the humanoid maps)") != std::string::npos);
  REQUIRE(turned.samples.size() == own);
  const Eigen::Quaterniond half_turn(Eigen::AngleAxisd(3.14159265358979, Eigen::Vector3d::UnitY()));
  const int left_lower_leg = with_clips.humanoid.joint(HumanBone::kLeftLowerLeg);
  REQUIRE(left_lower_leg >= 0);
  REQUIRE(turned.humanoid.joint(HumanBone::kLeftLowerLeg) >= 0);
  double worst_turned = 0;
  for (size_t k = 0; k < own; ++k) {
    Matrix4dVector a, b;
    forward_kinematics(with_clips.skeleton, with_clips.samples[k].pose, a);
    forward_kinematics(turned.skeleton, turned.samples[k].pose, b);
    const Eigen::Vector3d shin_a = (a[with_clips.humanoid.joint(HumanBone::kLeftFoot)].block<3, 1>(0, 3) -
                                    a[left_lower_leg].block<3, 1>(0, 3))
                                       .normalized();
    const Eigen::Vector3d shin_b = (b[turned.humanoid.joint(HumanBone::kLeftFoot)].block<3, 1>(0, 3) -
                                    b[turned.humanoid.joint(HumanBone::kLeftLowerLeg)].block<3, 1>(0, 3))
                                       .normalized();
    worst_turned = std::max(worst_turned, std::acos(std::clamp((half_turn * shin_a).dot(shin_b), -1.0, 1.0)));
  }
  INFO("worst left shin direction after the half turn: " << worst_turned * 180 / 3.14159265358979
                                                         << " degrees");
  CHECK(worst_turned < 1.0 * 3.14159265358979 / 180);
}

TEST_CASE(
    "sample poses across humanoids (--poses OTHER.glb): the dancer's standing poses keep RobotExpressive's "
    "feet on its ground",
    "[io][humanoid][corpus]") {
  TANGIBLE_REQUIRE_CORPUS();
  Rig dancer = source_test_rig(source_asset("dancer.glb"), false);
  Rig robot = source_test_rig(test::corpus_dir() / "RobotExpressive/RobotExpressive.glb", true);
  REQUIRE(dancer.humanoid.is_humanoid());
  REQUIRE(robot.humanoid.is_humanoid());
  auto r = io::apply_sample_pose_source(robot, source_asset("dancer.glb").string());
  REQUIRE(r);
  CHECK(r->line.find("(retargeted through the humanoid maps)") != std::string::npos);
  REQUIRE(robot.samples.size() == dancer.samples.size());
  // Standing: both of the dancer's feet within 1% of its bind diagonal of their bind heights.
  const Skeleton &ds = dancer.skeleton, &rs = robot.skeleton;
  const double dd = bind_diagonal(ds), rd = bind_diagonal(rs);
  const Pose dancer_bind = bind_pose(ds), robot_bind = bind_pose(rs);
  int standing = 0;
  double worst = 0;
  for (size_t k = 0; k < dancer.samples.size(); ++k) {
    bool stands = true;
    for (bool left : {true, false})
      stands &= std::abs(source_foot_height(ds, dancer.humanoid, dancer.samples[k].pose, left) -
                         source_foot_height(ds, dancer.humanoid, dancer_bind, left)) < 0.01 * dd;
    if (!stands) continue;
    ++standing;
    for (bool left : {true, false})
      worst = std::max(worst, std::abs(source_foot_height(rs, robot.humanoid, robot.samples[k].pose, left) -
                                       source_foot_height(rs, robot.humanoid, robot_bind, left)) /
                                  rd);
  }
  INFO(standing << " standing poses of " << dancer.samples.size() << "; worst foot off the ground "
                << 100 * worst << "% of the bind diagonal");
  REQUIRE(standing > 0);
  CHECK(worst <= 0.02);
}
