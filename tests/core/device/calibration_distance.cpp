#include "core/device/calibration_distance.h"

#include <cmath>
#include <numbers>

#include "test_support.h"

using namespace tangible;

namespace {
constexpr double kDegree = std::numbers::pi / 180.0;
}

TEST_CASE("calibration distance of nothing and of unreadable parts", "[calibration]") {
  const DeviceCalibration none;
  const CalibrationDistance empty = calibration_distance(none, {});
  CHECK(empty.angle == -1);
  CHECK_FALSE(empty.far());
  CHECK(calibration_distance_message(empty).find("nothing to calibrate") != std::string::npos);
  // A non-finite reading is infinitely far: never calibrated without asking.
  const CalibrationDistance bad = calibration_distance(none, {{3, {0, 0, NAN, 0}}});
  CHECK(bad.far());
  CHECK(bad.part == 3);
  CHECK(bad.angle == 2);
  CHECK(calibration_summary(none) == "not calibrated");
}

TEST_CASE("calibrating far from straight asks, near straight does not", "[calibration]") {
  DeviceCalibration c;
  // Part 7 was calibrated with its sensors reading these angles when straight.
  const std::array<double, 4> straight{0.3, -1.2, 3.1, -3.0};
  REQUIRE(calibrate_straight(c, {{7, straight}}));
  // Near straight (10 degrees on one bend, across the +-pi wrap): no confirmation.
  std::array<double, 4> near = straight;
  near[2] = wrap_angle(near[2] + 10 * kDegree);
  CalibrationDistance d = calibration_distance(c, {{7, near}});
  CHECK(d.worst == Approx(10 * kDegree));
  CHECK_FALSE(d.far());
  // 25 degrees of twist on part 7, 5 on an uncalibrated part 9 that reads its own zero: asks, names part 7.
  std::array<double, 4> twisted = straight;
  twisted[3] = wrap_angle(twisted[3] - 25 * kDegree);
  d = calibration_distance(c, {{9, {5 * kDegree, 0, 0, 0}}, {7, twisted}});
  CHECK(d.far());
  CHECK(d.part == 7);
  CHECK(d.angle == 3);
  CHECK(d.worst == Approx(25 * kDegree));
  const std::string m = calibration_distance_message(d, "J2");
  CHECK(m.find("J2 twist2 reads 25.0 degrees") != std::string::npos);
  CHECK(calibration_distance_message(d).find("part 00000007") != std::string::npos);
  // A tighter threshold asks sooner.
  CHECK(calibration_distance(c, {{7, near}}).far(5 * kDegree));
  CHECK(calibration_summary(c).find("1 joint calibrated") != std::string::npos);
  CHECK(calibration_summary(c).find("177.6 degrees") != std::string::npos);  // 3.1 rad
}
