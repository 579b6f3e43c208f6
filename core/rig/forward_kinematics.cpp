#include "core/rig/forward_kinematics.h"

#include <cassert>

namespace tangible {

void forward_kinematics(const Skeleton& skeleton, const Pose& pose, Matrix4dVector& world) {
  const int n = skeleton.joint_count();
  assert(static_cast<int>(pose.local.size()) == n);
  world.resize(n);
  for (int i = 0; i < n; ++i) {
    const int p = skeleton.parents[i];
    const Eigen::Matrix4d local = pose.local[i].matrix();
    world[i] = p < 0 ? Eigen::Matrix4d(skeleton.root_parent_world[i] * local) : Eigen::Matrix4d(world[p] * local);
  }
}

Pose bind_pose(const Skeleton& skeleton) { return Pose{skeleton.bind_local}; }
Pose default_pose(const Skeleton& skeleton) { return Pose{skeleton.default_local}; }

Eigen::MatrixX3d joint_positions(const Matrix4dVector& world) {
  Eigen::MatrixX3d p(static_cast<Eigen::Index>(world.size()), 3);
  for (size_t i = 0; i < world.size(); ++i) p.row(static_cast<Eigen::Index>(i)) = world[i].block<3, 1>(0, 3).transpose();
  return p;
}

double bind_diagonal(const Skeleton& skeleton) {
  if (skeleton.joint_count() == 0) return 0.0;
  Matrix4dVector world;
  forward_kinematics(skeleton, bind_pose(skeleton), world);
  const Eigen::MatrixX3d p = joint_positions(world);
  return (p.colwise().maxCoeff() - p.colwise().minCoeff()).norm();
}

}  // namespace tangible
