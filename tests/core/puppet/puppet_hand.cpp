// The whole skeleton as a puppet without a device (issue 26 item 4, core/puppet/puppet_hand_plan.h): every
// deforming bone a handle, chains that end at the skeleton's branchings, reach, rotate and undo, on the
// two-armed fixture (puppet_fixture.h) with its clips and plan ignored.
#include <cmath>
#include <string>

#include "core/puppet/puppet_hand_plan.h"
#include "core/rig/forward_kinematics.h"
#include "core/rig/transform.h"
#include "puppet_fixture.h"
#include "test_support.h"

using namespace tangible;

TEST_CASE("puppet_hand_plan: a skeleton with no bone to pose is refused", "[puppet][hand]") {
  Rig rig;
  Trs t;
  rig.skeleton.names = {"lonely"};
  rig.skeleton.parents = {-1};
  rig.skeleton.gltf_nodes = {1};
  rig.skeleton.bind_local = {t};
  rig.skeleton.default_local = {t};
  rig.skeleton.root_parent_world = {Eigen::Matrix4d::Identity()};
  rig.skeleton.deforming = {1};
  CHECK(puppet_hand_plan(rig.skeleton).parts.empty());
  Plan plan;
  auto made = make_hand_puppet(rig, plan);
  REQUIRE(!made);
  CHECK(made.error().find("nothing to pose") != std::string::npos);
}

TEST_CASE("puppet_hand_plan: every deforming bone with a child is a part, and chains end at branchings",
          "[puppet][hand]") {
  Rig rig = test::make_puppet_fixture().rig;
  rig.samples.clear();  // a character without sample poses
  rig.clips.clear();
  rig.skeleton.deforming[5] = 0;  // wrist_L does not deform: no handle
  const Plan plan = puppet_hand_plan(rig.skeleton);
  // Joints with a child: root, spine, chest, shoulder/elbow/wrist x2 (fingers are leaves); wrist_L left out.
  CHECK(plan.joint_part_count() == 8);
  int splitters = 0;
  for (const PlanPart& p : plan.parts) {
    if (p.kind == PartKind::kSplitter) {
      ++splitters;
      CHECK(rig.skeleton.names[p.joint] == "chest");
    } else {
      CHECK(p.joint != 5);
      CHECK(p.pre.isApprox(rig.skeleton.bind_local[p.joint].rotation));
    }
    CHECK(p.parent < static_cast<int>(&p - plan.parts.data()));
  }
  CHECK(splitters == 1);
  Plan kept;
  auto made = make_hand_puppet(rig, kept);
  REQUIRE(made);
  PuppetSession& ps = *made;
  CHECK(ps.retarget().bones.size() == 8);
  // Two chains, one per arm, each from the shoulder to the last deforming bone; tips at the fingers.
  REQUIRE(ps.effectors().size() == 2);
  for (const PuppetEffector& e : ps.effectors()) {
    const std::string tip = rig.skeleton.names[e.joint];
    CHECK((tip == "finger_L" || tip == "finger_R"));
    CHECK(rig.skeleton.names[e.chain_bones.back()].rfind("shoulder", 0) == 0);
  }
  CHECK(ps.joint_limits().empty());

  // Reach: a reachable point (a pose of the arm's own bones) is reached within 1% of the bind diagonal.
  const int e = 0;
  const PuppetEffector& eff = ps.effectors()[e];
  Pose target_pose = bind_pose(rig.skeleton);
  for (int b : eff.chain_bones)
    target_pose.local[b].rotation =
        Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.3, 0.2, 1).normalized()));
  Matrix4dVector world;
  forward_kinematics(rig.skeleton, target_pose, world);
  const Eigen::Vector3d target = world[eff.joint].block<3, 1>(0, 3);
  const Eigen::Vector3d start = ps.effector_position(e);
  REQUIRE((target - start).norm() > 0.05 * ps.diagonal());
  ps.begin_edit();
  for (int frame = 1; frame <= 10; ++frame) ps.reach(e, start + (target - start) * (frame / 10.0));
  CHECK((ps.effector_position(e) - target).norm() / ps.diagonal() < 0.01);
  REQUIRE(ps.end_edit());
  // Rotate a single bone (the spine); the other arm's bones keep their bind rotation.
  const Pose before = ps.pose();
  ps.begin_edit();
  ps.rotate_driven(1, Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ())));
  REQUIRE(ps.end_edit());
  CHECK(ps.pose().local[1].rotation.angularDistance(before.local[1].rotation) > 0.3);
  // Undo restores exactly.
  REQUIRE(ps.undo());
  for (size_t j = 0; j < before.local.size(); ++j)
    CHECK(ps.pose().local[j].rotation.coeffs() == before.local[j].rotation.coeffs());
}
