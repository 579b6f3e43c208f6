#include "core/live/live_pose.h"

#include "core/rig/skinning.h"
#include "core/rig/transform.h"
#include "pose_space_fixture.h"
#include "test_support.h"

using namespace tangible;

namespace {

struct Fixture {
  Rig rig;
  Plan plan;
};

// A synthetic 60-joint rig whose plan drives 8 bones, with 20 sample poses (tests/pose_space_fixture.h).
const Fixture& synthetic() {
  static const Fixture f = [] {
    test::PoseSpaceFixture ps = test::make_pose_space_fixture(60, 8, 20, 3);
    return Fixture{ps.rig, ps.plan};
  }();
  return f;
}

}  // namespace

TEST_CASE("live pose rejects a plan of another rig and unknown methods", "[live_pose]") {
  const Fixture& f = synthetic();
  const Fixture other = [] {
    test::PoseSpaceFixture ps = test::make_pose_space_fixture(5, 2, 4, 9);
    return Fixture{ps.rig, ps.plan};
  }();
  CHECK_FALSE(LivePose::create(other.rig, f.plan).ok());
  CHECK_FALSE(LivePose::create(f.rig, f.plan, "no-such-method").ok());
}

TEST_CASE("live pose reproduces the plan's device-reached poses and skins them", "[live_pose]") {
  const Fixture& f = synthetic();
  REQUIRE_FALSE(f.plan.samples.empty());
  for (const std::string method : {"", "rigid", "delaunay"}) {
    INFO("method " << method);
    auto lp = LivePose::create(f.rig, f.plan, method);
    REQUIRE(lp.ok());
    const Skeleton& s = f.rig.skeleton;
    for (const PlanSample& sample : f.plan.samples) {
      lp->update(sample.device_rotations);
      const Retarget& rt = lp->retarget();
      for (size_t d = 0; d < rt.bones.size(); ++d) {
        const int bone = rt.bones[d];
        CHECK(quat_angle(lp->pose().local[bone].rotation, sample.local_rotations[bone]) < 1e-9);
      }
      // world and skinning against the reference FK and skinning
      Matrix4dVector world, bind_world, skin;
      forward_kinematics(s, lp->pose(), world);
      forward_kinematics(s, bind_pose(s), bind_world);
      skinning_matrices(world, bind_world, skin);
      for (int j = 0; j < s.joint_count(); ++j) {
        CHECK((lp->world()[j] - world[j]).cwiseAbs().maxCoeff() < 1e-9);
        CHECK((lp->skinning()[j] - skin[j]).cwiseAbs().maxCoeff() < 1e-6);
      }
    }
  }
}

TEST_CASE("live pose: angles path and root placement", "[live_pose]") {
  const Fixture& f = synthetic();
  auto lp = LivePose::create(f.rig, f.plan);
  REQUIRE(lp.ok());
  const PlanSample& sample = f.plan.samples.back();
  std::vector<JointAngles> angles(f.plan.parts.size());
  for (size_t i = 0; i < angles.size(); ++i)
    if (f.plan.parts[i].kind == PartKind::kJoint)
      angles[i] = joint_angles_from_rotation(sample.device_rotations[i]);
  lp->update_from_angles(angles);
  const Matrix4dVector at_origin = lp->world();
  for (int bone : lp->retarget().bones)
    CHECK(quat_angle(lp->pose().local[bone].rotation, sample.local_rotations[bone]) < 1e-9);
  Trs placement;
  placement.translation = Eigen::Vector3d(1, 2, 3);
  placement.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()));
  lp->update_from_angles(angles, placement);
  // Every joint moves rigidly with the placement (applied above the roots).
  for (const int r : lp->roots()) {
    const Eigen::Matrix4d expect = f.rig.skeleton.root_parent_world[r] * placement.matrix() *
                                   f.rig.skeleton.root_parent_world[r].inverse() * at_origin[r];
    CHECK((lp->world()[r] - expect).cwiseAbs().maxCoeff() < 1e-9);
  }
}
