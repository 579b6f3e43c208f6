// forward_kinematics: local joint transforms -> world matrices (the reference FK; hot loops may use
// specialised versions, tested against this one).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/StdVector>

#include "core/rig/pose.h"
#include "core/rig/skeleton.h"

namespace tangible {

using Matrix4dVector = std::vector<Eigen::Matrix4d, Eigen::aligned_allocator<Eigen::Matrix4d>>;

// Inputs:  skeleton  #J joints, parents before children
//          pose      #J local transforms (roots relative to skeleton.root_parent_world)
// Output:  world     #J world (scene) matrices, world[i] = world[parent] * local[i]
void forward_kinematics(const Skeleton& skeleton, const Pose& pose, Matrix4dVector& world);

// The bind pose and the default (node TRS) pose as Poses.
Pose bind_pose(const Skeleton& skeleton);
Pose default_pose(const Skeleton& skeleton);

// #J x 3 world positions of the joints (translation column of each world matrix).
Eigen::MatrixX3d joint_positions(const Matrix4dVector& world);

// Diagonal of the axis-aligned box of the joints' world bind positions (the size unit for errors).
double bind_diagonal(const Skeleton& skeleton);

}  // namespace tangible
