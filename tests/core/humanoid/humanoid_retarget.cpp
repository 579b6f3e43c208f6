#include "core/humanoid/humanoid_retarget.h"

#include "core/humanoid/humanoid_recognition.h"
#include "core/humanoid/pose_library.h"
#include "core/rig/forward_kinematics.h"
#include "humanoid_test_rigs.h"
#include "test_support.h"

using namespace tangible;

TEST_CASE("humanoid retarget: nothing when either side is not a humanoid, wrong-sized poses skipped",
          "[humanoid]") {
  const Skeleton sk = test::make_test_humanoid();
  const HumanoidMap m = recognize_humanoid(sk);
  const std::vector<SamplePose> poses = library_sample_poses(sk, m);
  CHECK(retarget_humanoid_poses(sk, HumanoidMap{}, poses, sk, m).empty());
  CHECK(retarget_humanoid_poses(sk, m, poses, sk, HumanoidMap{}).empty());
  SamplePose bad;
  bad.pose.local.resize(3);
  CHECK(retarget_humanoid_poses(sk, m, {bad}, sk, m).empty());
}

TEST_CASE("humanoid retarget: T-pose source onto an A-pose target with longer legs and other names",
          "[humanoid]") {
  test::TestHumanoidOptions so, to;
  so.naming = test::HumanoidNaming::kMixamo;
  to.naming = test::HumanoidNaming::kUnreal, to.arm_down_degrees = 40.0, to.leg_scale = 1.3,
  to.odd_frames = true;
  const Skeleton src = test::make_test_humanoid(so), tgt = test::make_test_humanoid(to);
  const HumanoidMap ms = recognize_humanoid(src), mt = recognize_humanoid(tgt);
  REQUIRE(ms.is_humanoid());
  REQUIRE(mt.is_humanoid());
  const std::vector<SamplePose> src_poses = library_sample_poses(src, ms);
  const std::vector<SamplePose> out = retarget_humanoid_poses(src, ms, src_poses, tgt, mt);
  REQUIRE(out.size() == src_poses.size());
  // Every mapped bone points the same way in both (same body frame: both face +Z).
  const HumanBone pairs[][2] = {{HumanBone::kLeftUpperArm, HumanBone::kLeftLowerArm},
                                {HumanBone::kRightLowerArm, HumanBone::kRightHand},
                                {HumanBone::kLeftUpperLeg, HumanBone::kLeftLowerLeg},
                                {HumanBone::kRightLowerLeg, HumanBone::kRightFoot},
                                {HumanBone::kSpine, HumanBone::kChest},
                                {HumanBone::kNeck, HumanBone::kHead}};
  Matrix4dVector ws, wt, wrest;
  forward_kinematics(tgt, bind_pose(tgt), wrest);
  for (size_t i = 0; i < out.size(); ++i) {
    INFO(library_pose_name(static_cast<int>(i)));
    forward_kinematics(src, src_poses[i].pose, ws);
    forward_kinematics(tgt, out[i].pose, wt);
    for (const auto& p : pairs) {
      const Eigen::Vector3d ds =
          (ws[ms.joint(p[1])].col(3) - ws[ms.joint(p[0])].col(3)).head<3>().normalized();
      const Eigen::Vector3d dt =
          (wt[mt.joint(p[1])].col(3) - wt[mt.joint(p[0])].col(3)).head<3>().normalized();
      CHECK(ds.dot(dt) > 1.0 - 1e-9);
    }
    CHECK(out[i].time == src_poses[i].time);
  }
  // Standing: the target's feet on the target's ground although its legs are longer.
  const int stand = 0;
  REQUIRE(library_pose_name(stand) == "stand");
  forward_kinematics(tgt, out[stand].pose, wt);
  for (HumanBone f : {HumanBone::kLeftFoot, HumanBone::kRightFoot})
    CHECK(std::abs(wt[mt.joint(f)](1, 3) - wrest[mt.joint(f)](1, 3)) < 0.02 * bind_diagonal(tgt));
}
