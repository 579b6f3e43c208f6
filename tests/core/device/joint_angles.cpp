// core/joint_angles: R = Rx(t1) Rz(a) Ry(b) Rx(t2), calibration, and the inverse with its twist split.
#include "core/device/joint_angles.h"

#include <cmath>
#include <random>
#include <numbers>

#include "test_support.h"

using namespace tangible;

namespace {
double dist(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) { return a.angularDistance(b); }
}  // namespace

TEST_CASE("joint angles: calibration wraps, and handles polarity and zero offsets", "[core][joint_angles]") {
  CHECK(wrap_angle(std::numbers::pi) == Approx(-std::numbers::pi));
  CHECK(wrap_angle(3 * std::numbers::pi + 0.1) == Approx(-std::numbers::pi + 0.1));
  CHECK(wrap_angle(-0.2) == Approx(-0.2));
  JointCalibration cal;
  cal.zero = {0.0, std::numbers::pi / 2, -std::numbers::pi / 2, 3.0};  // the original's 90-degree bend offsets are calibration
  cal.polarity = {1, -1, 1, -1};
  const JointAngles a{0.4, -0.3, 1.2, 2.9};
  const auto sensor = uncalibrate(a, cal);
  const JointAngles back = calibrate(sensor, cal);
  CHECK(back.twist1 == Approx(a.twist1));
  CHECK(back.bend_a == Approx(a.bend_a));
  CHECK(back.bend_b == Approx(a.bend_b));
  CHECK(back.twist2 == Approx(a.twist2));
  CHECK(sensor[1] == Approx(std::numbers::pi / 2 + 0.3));  // polarity -1 then the zero offset
  const JointAngles id = calibrate({0, 0, 0, 0}, JointCalibration{});
  CHECK((id.twist1 == 0 && id.bend_a == 0 && id.bend_b == 0 && id.twist2 == 0));
}

TEST_CASE("joint angles: the rotation is Rx(t1) Rz(a) Ry(b) Rx(t2) with the bone along +x",
          "[core][joint_angles]") {
  CHECK(dist(joint_rotation({}), Eigen::Quaterniond::Identity()) < 1e-12);
  // Twists alone turn about the bone and add up.
  const auto t = joint_rotation({0.3, 0, 0, 0.5});
  CHECK(dist(t, Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d::UnitX()))) < 1e-12);
  // Bend a about z takes the bone towards +y; bend b about y takes it towards -z.
  CHECK((joint_rotation({0, std::numbers::pi / 2, 0, 0}) * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm() <
        1e-12);
  CHECK((joint_rotation({0, 0, std::numbers::pi / 2, 0}) * Eigen::Vector3d::UnitX() + Eigen::Vector3d::UnitZ()).norm() <
        1e-12);
  // Twist 1 turns the bend plane: t1 = 90 deg makes bend a point the bone towards +z.
  CHECK((joint_rotation({std::numbers::pi / 2, std::numbers::pi / 4, 0, 0}) * Eigen::Vector3d::UnitX() -
         Eigen::Vector3d(std::sqrt(0.5), 0, std::sqrt(0.5)))
            .norm() < 1e-12);
}

TEST_CASE("joint angles: the inverse reproduces any rotation and splits the twist", "[core][joint_angles]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-std::numbers::pi, std::numbers::pi), bend(-1.4, 1.4);
  for (int i = 0; i < 200; ++i) {
    const JointAngles a{u(rng), bend(rng), bend(rng), u(rng)};
    const Eigen::Quaterniond r = joint_rotation(a);
    const JointAngles fixed = joint_angles_with_twist1(r, a.twist1);
    REQUIRE(dist(joint_rotation(fixed), r) < 1e-9);
    REQUIRE(std::abs(wrap_angle(fixed.bend_a - a.bend_a)) < 1e-7);
    const JointAngles even = joint_angles_from_rotation(r);
    REQUIRE(dist(joint_rotation(even), r) < 1e-9);
    REQUIRE(std::abs(even.bend_a) <= std::numbers::pi / 2 + 1e-9);
    REQUIRE(std::abs(even.bend_b) <= std::numbers::pi / 2 + 1e-9);
  }
  // Pure twist: split evenly between the two rings.
  const JointAngles tw = joint_angles_from_rotation(joint_rotation({0.0, 0.0, 0.0, 1.0}));
  CHECK(tw.twist1 == Approx(0.5).margin(1e-6));
  CHECK(tw.twist2 == Approx(0.5).margin(1e-6));
  CHECK(tw.bend_a == Approx(0).margin(1e-6));
}

TEST_CASE("joint angles: with a previous pose the inverse is continuous, also through endless twist",
          "[core][joint_angles]") {
  JointAngles prev{0, 0.2, -0.3, 0};
  double max_jump = 0;
  for (int k = 1; k <= 400; ++k) {  // twist ring 1 turns 2.5 times while the bends wobble
    const JointAngles truth{k * 0.04, 0.2 + 0.3 * std::sin(k * 0.05), -0.3, 0.1 * std::cos(k * 0.03)};
    const JointAngles a = joint_angles_from_rotation(joint_rotation(truth), &prev);
    REQUIRE(dist(joint_rotation(a), joint_rotation(truth)) < 1e-9);
    max_jump = std::max({max_jump, std::abs(a.twist1 - prev.twist1), std::abs(a.bend_a - prev.bend_a),
                         std::abs(a.bend_b - prev.bend_b), std::abs(a.twist2 - prev.twist2)});
    prev = a;
  }
  CHECK(max_jump < 0.1);
  // The nearest solution need not be the one that produced R (the twists are redundant), but it is
  // unwrapped: the twist kept turning past pi instead of jumping back by 2 pi.
  CHECK(std::abs(prev.twist1) + std::abs(prev.twist2) > std::numbers::pi);
}
