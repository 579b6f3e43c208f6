// core/device/joint_limits: the rotations a kit's joint reaches (a DIY joint: no second twist ring,
// end stops), and JointType::unrestricted.
#include <numbers>
#include <random>

#include "core/device/joint_limits.h"
#include "test_support.h"

using namespace tangible;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

JointType diy_joint() {
  JointType t;
  t.has_angle = {true, true, true, false};
  t.min_angle = {-170 * kDeg, -75 * kDeg, -75 * kDeg, JointType::kEndless};
  t.max_angle = {170 * kDeg, 75 * kDeg, 75 * kDeg, JointType::kEndless};
  return t;
}
}  // namespace

TEST_CASE("joint limits: a restricted joint type is not unrestricted", "[core][joint_limits]") {
  JointType t;
  CHECK(t.unrestricted());
  t.has_angle[3] = false;
  CHECK_FALSE(t.unrestricted());
  t = JointType{};
  t.max_angle[1] = 1.0;
  CHECK_FALSE(t.unrestricted());
  CHECK_FALSE(diy_joint().unrestricted());
}

TEST_CASE("joint limits: out-of-reach rotations are clamped to the end stops, missing angles held at 0",
          "[core][joint_limits]") {
  const JointType t = diy_joint();
  // A bend beyond the yoke's stop.
  const JointAngles far = reachable_joint_angles(joint_rotation({0.3, 100 * kDeg, 10 * kDeg, 0.0}), t);
  CHECK(far.twist2 == 0.0);
  CHECK(std::abs(far.bend_a) <= 75 * kDeg + 1e-12);
  CHECK(std::abs(far.bend_b) <= 75 * kDeg + 1e-12);
  // A rotation that needs twist2 but stays within the stops is still exactly reached (three angles
  // span every rotation): twist2 is moved into twist1 and the bends.
  const Eigen::Quaterniond r = joint_rotation({0.2, 0.3, -0.4, 0.5});
  const JointAngles a = reachable_joint_angles(r, t);
  CHECK(a.twist2 == 0.0);
  CHECK(joint_rotation(a).angularDistance(r) < 1e-12);
  // A paper joint is left alone.
  CHECK(reachable_joint_rotation(r, JointType{}).angularDistance(r) == 0.0);
}

TEST_CASE("joint limits: the three-angle decompositions are exact", "[core][joint_limits]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.4, 1.4), tw(-3.0, 3.0);
  for (int i = 0; i < 200; ++i) {
    const JointAngles a2{tw(rng), u(rng), u(rng), 0.0};
    const JointAngles b2 = joint_angles_without_twist2(joint_rotation(a2));
    CHECK(b2.twist1 == Approx(a2.twist1).margin(1e-9));
    CHECK(b2.bend_a == Approx(a2.bend_a).margin(1e-9));
    CHECK(b2.bend_b == Approx(a2.bend_b).margin(1e-9));
    CHECK(b2.twist2 == 0.0);
    const JointAngles a1{0.0, u(rng), u(rng), tw(rng)};
    const JointAngles b1 = joint_angles_without_twist1(joint_rotation(a1));
    CHECK(b1.twist2 == Approx(a1.twist2).margin(1e-9));
    CHECK(b1.bend_a == Approx(a1.bend_a).margin(1e-9));
    CHECK(b1.bend_b == Approx(a1.bend_b).margin(1e-9));
    CHECK(b1.twist1 == 0.0);
  }
}
