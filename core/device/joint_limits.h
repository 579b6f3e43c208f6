// joint_limits: the rotations a kit's joint part can reach (kit.h JointType: which of the four angles
// it has, and their end stops). A DIY joint without a second twist ring is R = Rx(twist1) Rz(a) Ry(b):
// still every rotation (bend a within +-90 degrees), but with end stops some rotations are out of reach.
#pragma once

#include <Eigen/Geometry>

#include "core/device/joint_angles.h"
#include "core/device/kit.h"

namespace tangible {

// The exact angles of R with twist2 = 0: R = Rx(twist1) Rz(bend_a) Ry(bend_b), bend_a in [-pi/2, pi/2].
JointAngles joint_angles_without_twist2(const Eigen::Quaterniond& r);
// The exact angles of R with twist1 = 0: R = Rz(bend_a) Ry(bend_b) Rx(twist2), bend_b in [-pi/2, pi/2].
JointAngles joint_angles_without_twist1(const Eigen::Quaterniond& r);

// Angles of a rotation the joint can take, near R: R's angles in the joint's own decomposition (a
// missing twist held at 0; with both twists, the even split of joint_angles_from_rotation), missing
// angles set to 0 and each angle clamped to its end stops. For an unrestricted joint these are exactly
// R's angles. joint_rotation(result) is then reachable; it equals R when R was.
JointAngles reachable_joint_angles(const Eigen::Quaterniond& r, const JointType& type);
// joint_rotation(reachable_joint_angles(r, type)), or r itself for an unrestricted joint.
Eigen::Quaterniond reachable_joint_rotation(const Eigen::Quaterniond& r, const JointType& type);

}  // namespace tangible
