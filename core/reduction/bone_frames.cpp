#include "core/reduction/bone_frames.h"

#include <cmath>
#include <numbers>

#include "core/rig/forward_kinematics.h"
#include "core/rig/transform.h"

namespace tangible {

Eigen::Quaterniond shortest_rotation(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d an = a.normalized(), bn = b.normalized();
  if (an.dot(bn) < -1.0 + 1e-12) {
    Eigen::Vector3d axis = an.cross(Eigen::Vector3d::UnitX());
    if (axis.norm() < 1e-6) axis = an.cross(Eigen::Vector3d::UnitY());
    return Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi, axis.normalized()));
  }
  return from_two_vectors(an, bn).normalized();
}

BoneFrames bone_frames(const Skeleton& sk) {
  const int n = sk.joint_count();
  BoneFrames f;
  f.world.resize(n);
  f.align.resize(n);
  f.position.resize(n);
  f.direction.resize(n);
  Matrix4dVector bind_world;
  forward_kinematics(sk, bind_pose(sk), bind_world);
  const auto children = sk.children();
  for (int j = 0; j < n; ++j) {
    f.position[j] = bind_world[j].block<3, 1>(0, 3);
    if (sk.parents[j] < 0)
      f.world[j] = Eigen::Quaterniond(decompose(bind_world[j]).rotation).normalized();
    else
      f.world[j] = (f.world[sk.parents[j]] * sk.bind_local[j].rotation).normalized();
  }
  for (int j = 0; j < n; ++j) {
    // Direction in the rotation-only world frame, from positions (so scales do not bend it).
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    for (int c : children[j]) {
      const Eigen::Vector3d s = f.position[c] - f.position[j];
      if (s.norm() > 1e-9) d += s.normalized();
    }
    if (d.norm() < 1e-9 && sk.parents[j] >= 0) d = f.position[j] - f.position[sk.parents[j]];
    if (d.norm() < 1e-9) d = f.world[j] * Eigen::Vector3d::UnitX();
    d.normalize();
    f.direction[j] = d;
    f.align[j] = shortest_rotation(f.world[j].conjugate() * d, Eigen::Vector3d::UnitX());
  }
  return f;
}

}  // namespace tangible
