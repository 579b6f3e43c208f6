#include "core/device/joint_limits.h"

#include <algorithm>
#include <cmath>

namespace tangible {

namespace {
Eigen::Matrix3d limits_ry(double t) {
  return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d limits_rz(double t) {
  return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}
}  // namespace

JointAngles joint_angles_without_twist2(const Eigen::Quaterniond& r) {
  // First row of R: e_x^T Rx(t1) = e_x^T, so it is e_x^T Rz(a) Ry(b) = (cos a cos b, -sin a, cos a sin b).
  const Eigen::Matrix3d m = r.normalized().toRotationMatrix();
  JointAngles out;
  out.bend_a = std::asin(std::clamp(-m(0, 1), -1.0, 1.0));
  out.bend_b = std::atan2(m(0, 2), m(0, 0));
  const Eigen::Matrix3d t1 = m * (limits_rz(out.bend_a) * limits_ry(out.bend_b)).transpose();  // Rx(twist1)
  out.twist1 = std::atan2(t1(2, 1), t1(1, 1));
  return out;
}

JointAngles joint_angles_without_twist1(const Eigen::Quaterniond& r) {
  // First column of R: Rz(a) Ry(b) e_x = (cos a cos b, sin a cos b, -sin b).
  const Eigen::Matrix3d m = r.normalized().toRotationMatrix();
  JointAngles out;
  out.bend_b = std::asin(std::clamp(-m(2, 0), -1.0, 1.0));
  out.bend_a = std::atan2(m(1, 0), m(0, 0));
  const Eigen::Matrix3d t2 = (limits_rz(out.bend_a) * limits_ry(out.bend_b)).transpose() * m;  // Rx(twist2)
  out.twist2 = std::atan2(t2(2, 1), t2(1, 1));
  return out;
}

JointAngles reachable_joint_angles(const Eigen::Quaterniond& r, const JointType& type) {
  JointAngles a;
  if (!type.has_angle[3] && type.has_angle[0])
    a = joint_angles_without_twist2(r);
  else if (!type.has_angle[0] && type.has_angle[3])
    a = joint_angles_without_twist1(r);
  else
    a = joint_angles_from_rotation(r);
  double* v[4] = {&a.twist1, &a.bend_a, &a.bend_b, &a.twist2};
  for (int i = 0; i < 4; ++i)
    *v[i] = type.has_angle[i] ? std::clamp(*v[i], type.min_angle[i], type.max_angle[i]) : 0.0;
  return a;
}

Eigen::Quaterniond reachable_joint_rotation(const Eigen::Quaterniond& r, const JointType& type) {
  if (type.unrestricted()) return r;
  return joint_rotation(reachable_joint_angles(r, type));
}

}  // namespace tangible
