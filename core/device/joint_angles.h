// Joint angles <-> rotation of one joint part (bone along +x).
//   R = Rx(twist1) * Rz(bend_a) * Ry(bend_b) * Rx(twist2)
// Four angles for three degrees of freedom: the two twists are redundant (only their sum matters when
// the bends are zero), so the inverse must choose how to split the twist.
// Sensors read angles with zero offsets and polarities that depend on how the magnets were mounted
// (the original host code added fixed 90-degree bend offsets): that is per-part calibration, kept apart.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace tangible {

struct JointAngles {
  double twist1 = 0, bend_a = 0, bend_b = 0, twist2 = 0;  // radians
};

// R = Rx(twist1) Rz(bend_a) Ry(bend_b) Rx(twist2): the joint's outlet frame in its inlet frame.
Eigen::Quaterniond joint_rotation(const JointAngles& a);

// Per-part calibration: angle_i = polarity_i * wrap(sensor_i - zero_i), i in (twist1, a, b, twist2).
struct JointCalibration {
  std::array<double, 4> zero{0, 0, 0, 0};      // sensor reading at angle 0, radians
  std::array<double, 4> polarity{1, 1, 1, 1};  // +1 or -1
};

// Sensor angles (radians, as decoded from the wire) to model angles, each wrapped to [-pi, pi).
JointAngles calibrate(const std::array<double, 4>& sensor, const JointCalibration& cal);
// Model angles to what the sensors read (the simulator's side), each wrapped to [-pi, pi).
std::array<double, 4> uncalibrate(const JointAngles& a, const JointCalibration& cal);

// The exact angles with the given twist1 that give R (bends: bend_b in [-pi/2, pi/2]).
JointAngles joint_angles_with_twist1(const Eigen::Quaterniond& r, double twist1);

// The inverse, choosing the twist split:
//   * with `previous`: the solution closest to it (continuity for a moving joint; twists unwrapped
//     to stay near the previous values, so endless twist does not jump by 2 pi);
//   * without: the bends within +-bend_limit if possible, and the twist split evenly (twist1 ~ twist2).
// joint_rotation(result) equals r to round-off in both cases.
JointAngles joint_angles_from_rotation(const Eigen::Quaterniond& r, const JointAngles* previous = nullptr,
                                       double bend_limit = 1.5707963267948966);

// Angle wrapped to [-pi, pi).
double wrap_angle(double radians);

}  // namespace tangible
