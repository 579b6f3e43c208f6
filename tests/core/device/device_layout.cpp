#include "core/device/device_layout.h"

#include <cmath>
#include <numbers>

#include "plan_fixtures.h"
#include "test_support.h"

using namespace tangible;

TEST_CASE("device_layout rejects wrong rotation counts", "[device_layout]") {
  // The plan's rules are validate_plan's (tests/core/device/plan.cpp).
  const Plan plan = test::branching_test_plan();
  auto r = device_layout(plan, std::vector<Eigen::Quaterniond>(3, Eigen::Quaterniond::Identity()));
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().find("3 rotations for 9 parts") != std::string::npos);
}

TEST_CASE("device_layout of a straight chain adds the part lengths", "[device_layout]") {
  Plan plan;
  plan.kit = test::default_test_kit();
  plan.parts = {test::joint_part("J1", -1, 0, 0), test::joint_part("J2", 0, 0, 1)};
  auto r = device_layout(plan);
  REQUIRE(r.ok());
  const double joint = 34.6 + 31.6;
  CHECK(r->parts[0].centre.isApprox(Eigen::Vector3d(34.6, 0, 0)));
  CHECK(r->parts[1].inlet.translation().isApprox(Eigen::Vector3d(joint, 0, 0)));
  CHECK(r->parts[1].outlets[0].translation().isApprox(Eigen::Vector3d(2 * joint, 0, 0)));
  CHECK(r->bounds.max().x() == Approx(2 * joint));
}

TEST_CASE("device_layout bends joints about their pivot and follows splitter outlets", "[device_layout]") {
  Plan plan = test::branching_test_plan();
  JointAngles bend;
  bend.bend_a = std::numbers::pi / 2;  // J1 turns its outlet from +x to +y about the pivot
  plan.parts[0].rest_rotation = joint_rotation(bend);
  auto r = device_layout(plan);
  REQUIRE(r.ok());
  const DeviceLayout& L = *r;
  CHECK(L.parts[0].outlets[0].translation().isApprox(Eigen::Vector3d(34.6, 31.6, 0), 1e-9));
  CHECK((L.parts[0].outlets[0].linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  // S1 (5-way) continues along +y: centre 19 mm past J1's outlet; its outlet 1 (index 1, local +y) points
  // to world -x, 21.5 mm from the centre.
  const Eigen::Vector3d centre(34.6, 31.6 + 19.0, 0);
  CHECK(L.parts[1].centre.isApprox(centre, 1e-9));
  CHECK(L.parts[1].outlets.size() == 5);
  CHECK(L.parts[1].outlets[1].translation().isApprox(centre + Eigen::Vector3d(-21.5, 0, 0), 1e-9));
  // J2 plugs there and points out of it.
  CHECK(L.parts[2].inlet.isApprox(L.parts[1].outlets[1], 1e-12));
  CHECK((L.parts[2].inlet.linear() * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitX(), 1e-9));
  // The phantom has no size: J3's inlet is J2's outlet.
  CHECK(L.parts[4].inlet.translation().isApprox(L.parts[2].outlets[0].translation(), 1e-9));
  // Y splitter outlets are 60 degrees off its axis.
  const Eigen::Vector3d axis = L.parts[6].inlet.linear() * Eigen::Vector3d::UnitX();
  for (const Eigen::Isometry3d& o : L.parts[6].outlets)
    CHECK(std::acos(axis.dot(o.linear() * Eigen::Vector3d::UnitX())) == Approx(std::numbers::pi / 3));
}

TEST_CASE("device_layout matches the plan.h frame chain for any rotations", "[device_layout]") {
  Plan plan = test::branching_test_plan();
  std::vector<Eigen::Quaterniond> R(plan.parts.size(), Eigen::Quaterniond::Identity());
  for (size_t i = 0; i < R.size(); ++i)
    if (plan.parts[i].kind == PartKind::kJoint)
      R[i] = joint_rotation({0.3 * i, 0.2 - 0.1 * i, 0.15 * i, -0.4});
  plan.parts[6].orientation = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX());
  auto r = device_layout(plan, R);
  REQUIRE(r.ok());
  // Frame chain of plan.h: F_child = F_parent * R_joint (joints), F_parent * outlet_rotation * orientation.
  std::vector<Eigen::Quaterniond> F(plan.parts.size());
  for (size_t i = 0; i < plan.parts.size(); ++i) {
    const PlanPart& p = plan.parts[i];
    Eigen::Quaterniond plug = Eigen::Quaterniond::Identity();
    if (p.parent >= 0) {
      const PlanPart& q = plan.parts[p.parent];
      if (q.kind == PartKind::kJoint)
        plug = F[p.parent] * R[p.parent];
      else if (q.phantom)
        plug = F[p.parent];
      else
        plug = F[p.parent] * outlet_rotation(plan.kit.splitters[q.splitter_type], p.parent_outlet);
    }
    F[i] = p.kind == PartKind::kSplitter ? plug * p.orientation : plug;
    CHECK(Eigen::Quaterniond(r->parts[i].inlet.linear()).angularDistance(F[i]) < 1e-9);
  }
}
