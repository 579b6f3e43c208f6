#include "core/device/calibration.h"

#include <cmath>
#include <numbers>

#include "core/rig/transform.h"
#include "test_support.h"

using namespace tangible;

TEST_CASE("calibration rejects bad readings and changes nothing then", "[calibration]") {
  DeviceCalibration c;
  CHECK_FALSE(calibrate_straight(c, {{0, {0, 0, 0, 0}}}));
  CHECK_FALSE(calibrate_straight(c, {{5, {0, 0, 0, 0}}, {6, {0, NAN, 0, 0}}}));
  CHECK(c.parts.empty());
}

TEST_CASE("hold straight and calibrate: the straight device reads identity", "[calibration]") {
  DeviceCalibration c;
  const std::array<double, 4> straight{0.3, -1.2, 3.1, -3.0};
  REQUIRE(calibrate_straight(c, {{7, straight}}));
  const JointAngles zero = calibrated_angles(c, 7, straight);
  CHECK(quat_angle(joint_rotation(zero), Eigen::Quaterniond::Identity()) < 1e-12);
  // A bend of 20 degrees from straight reads as 20 degrees, across the +-pi wrap too.
  std::array<double, 4> bent = straight;
  bent[2] = wrap_angle(bent[2] + 20 * std::numbers::pi / 180);
  CHECK(calibrated_angles(c, 7, bent).bend_b == Approx(20 * std::numbers::pi / 180));
  // Uncalibrated parts pass through.
  CHECK(calibrated_angles(c, 8, straight).bend_a == Approx(-1.2));
  // Polarity is kept on re-calibration.
  c.parts[7].polarity[1] = -1;
  REQUIRE(calibrate_straight(c, {{7, bent}}));
  CHECK(c.parts[7].polarity[1] == -1);
}
