// bone_frames: the bind-pose frames the device geometry is built from (docs/reduction.md).
//
//   W_j  rotation-only world frame of joint j at bind: W_root = rotation of the root's world bind matrix
//        (polar part), W_j = W_parent * q_bind_j (scales left out, as in the retargeting contract);
//   K_j  shortest rotation taking bone j's direction (local frame, towards the mean of its children, or
//        along its own segment for a leaf) to +x, so that a joint part's frame is F_j = W_j * K_j^-1
//        and its +x lies along the bone.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/rig/skeleton.h"

namespace tangible {

struct BoneFrames {
  std::vector<Eigen::Quaterniond> world;      // #J W_j
  std::vector<Eigen::Quaterniond> align;      // #J K_j
  std::vector<Eigen::Vector3d> position;      // #J world bind positions
  std::vector<Eigen::Vector3d> direction;     // #J world bone directions (unit)
  Eigen::Quaterniond part_frame(int j) const { return world[j] * align[j].conjugate(); }
};

BoneFrames bone_frames(const Skeleton& skeleton);

// Shortest rotation taking unit vector a to unit vector b (half-turn about a perpendicular when opposite).
Eigen::Quaterniond shortest_rotation(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace tangible
