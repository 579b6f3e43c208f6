// skinning: CPU linear-blend skinning, the reference that the GPU renderer is tested against.
#pragma once

#include <Eigen/Core>

#include "core/rig/forward_kinematics.h"
#include "core/rig/skinned_mesh.h"

namespace tangible {

// Skinning matrices: skin[j] = world[j] * inverse(bind_world[j]), both #J, world frame.
void skinning_matrices(const Matrix4dVector& world, const Matrix4dVector& bind_world, Matrix4dVector& skin);

// Inputs:  mesh   #V vertices in world bind space with up to kMaxInfluences weights each
//          skin   #J skinning matrices (see skinning_matrices)
// Outputs: positions #V x 3 and normals #V x 3 (unit) in world space; normals may be null.
void linear_blend_skinning(const SkinnedMesh& mesh, const Matrix4dVector& skin,
                           Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& positions,
                           Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>* normals);

// The same, skinning given bind-space vertices instead of the mesh's own (e.g. morphed ones, morphing.h):
// bind_positions and bind_normals #V x 3 (bind_normals may be null when normals is).
void linear_blend_skinning(const SkinnedMesh& mesh, const Matrix4dVector& skin,
                           const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& bind_positions,
                           const Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>* bind_normals,
                           Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>& positions,
                           Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>* normals);

}  // namespace tangible
