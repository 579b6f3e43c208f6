#include "core/device/retarget.h"

#include "pose_space_fixture.h"
#include "test_support.h"

using namespace tangible;
using tangible::test::make_pose_space_fixture;

TEST_CASE("make_retarget rejects plans that do not fit the skeleton", "[retarget]") {
  auto f = make_pose_space_fixture(12, 3, 4);
  SECTION("joint out of range") {
    f.plan.parts[1].joint = 12;
    const Result<Retarget> r = make_retarget(f.plan, f.rig.skeleton);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().find("parts/1") != std::string::npos);
  }
  SECTION("joint part driving nothing") {
    f.plan.parts[0].joint = -1;
    CHECK_FALSE(make_retarget(f.plan, f.rig.skeleton).ok());
  }
  SECTION("two parts on one bone") {
    f.plan.parts[2].joint = f.plan.parts[1].joint;
    const Result<Retarget> r = make_retarget(f.plan, f.rig.skeleton);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().find("already driven") != std::string::npos);
  }
  SECTION("zero or non-finite offsets") {
    f.plan.parts[0].pre = Eigen::Quaterniond(0, 0, 0, 0);
    CHECK_FALSE(make_retarget(f.plan, f.rig.skeleton).ok());
    f.plan.parts[0].pre = Eigen::Quaterniond(NAN, 0, 0, 0);
    CHECK_FALSE(make_retarget(f.plan, f.rig.skeleton).ok());
  }
  SECTION("parent after child") {
    f.plan.parts[0].parent = 2;
    CHECK_FALSE(make_retarget(f.plan, f.rig.skeleton).ok());
  }
  SECTION("device rotation arrays are checked") {
    const Result<Retarget> r = make_retarget(f.plan, f.rig.skeleton);
    REQUIRE(r.ok());
    std::vector<Eigen::Quaterniond> d(2, Eigen::Quaterniond::Identity());
    CHECK_FALSE(check_device_rotations(*r, d, "wire").ok());
    d.resize(3, Eigen::Quaterniond::Identity());
    CHECK(check_device_rotations(*r, d, "wire").ok());
    d[1] = Eigen::Quaterniond(0, 0, 0, 0);
    CHECK_FALSE(check_device_rotations(*r, d, "wire").ok());
  }
}

TEST_CASE("retarget reproduces the plan's device-reached poses", "[retarget]") {
  const auto f = make_pose_space_fixture(30, 6, 10);
  // A splitter between two joint parts must not disturb the part indexing.
  Plan plan = f.plan;
  PlanPart splitter;
  splitter.kind = PartKind::kSplitter;
  splitter.label = "S1";
  splitter.parent = 0;
  splitter.joint = 3;
  plan.parts.insert(plan.parts.begin() + 1, splitter);
  for (size_t p = 2; p < plan.parts.size(); ++p) plan.parts[p].parent += plan.parts[p].parent >= 1 ? 1 : 0;
  for (PlanSample& s : plan.samples)
    s.device_rotations.insert(s.device_rotations.begin() + 1, Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5));

  const Result<Retarget> r = make_retarget(plan, f.rig.skeleton);
  REQUIRE(r.ok());
  CHECK(r->part_count == 7);
  CHECK(r->bones == f.driven);
  for (const PlanSample& s : plan.samples) {
    REQUIRE(check_device_rotations(*r, s.device_rotations, "sample").ok());
    const Pose pose = retarget_pose(*r, f.rig.skeleton, s.device_rotations);
    for (int j = 0; j < f.rig.skeleton.joint_count(); ++j) {
      CHECK(quat_angle(pose.local[j].rotation, s.local_rotations[j]) < 1e-6);
      CHECK(pose.local[j].translation == f.rig.skeleton.bind_local[j].translation);
    }
    std::vector<Eigen::Quaterniond> driven(r->bones.size());
    retarget_driven(*r, s.device_rotations, driven);
    std::vector<Eigen::Quaterniond> full(f.rig.skeleton.joint_count(), Eigen::Quaterniond(0, 0, 0, 0));
    retarget(*r, s.device_rotations, full);
    for (size_t k = 0; k < r->bones.size(); ++k) {
      CHECK(quat_angle(driven[k], s.local_rotations[r->bones[k]]) < 1e-6);
      CHECK(full[r->bones[k]].coeffs() == driven[k].coeffs());
    }
    CHECK(full[0].coeffs().norm() == 0.0);  // untouched: not driven
  }
}

TEST_CASE("retarget at the rest rotations gives the bind pose", "[retarget]") {
  const auto f = make_pose_space_fixture(20, 5, 0);
  const Result<Retarget> r = make_retarget(f.plan, f.rig.skeleton);
  REQUIRE(r.ok());
  std::vector<Eigen::Quaterniond> rest;
  for (const PlanPart& p : f.plan.parts) rest.push_back(p.rest_rotation);
  const Pose pose = retarget_pose(*r, f.rig.skeleton, rest);
  for (int j = 0; j < 20; ++j)
    CHECK(quat_angle(pose.local[j].rotation, f.rig.skeleton.bind_local[j].rotation) < 1e-9);
}
