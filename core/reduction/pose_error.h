// pose_error: the reduction's objective (paper Eq. 1) and the plain position error, for one sample pose.
//
// Device pose (what a device with joints on some bones reaches): every joint keeps the sample's local
// translation and scale; its local rotation is the device's (driven bones) or its bind rotation (all
// others); root joints take their world placement from the sample (the device senses local rotations
// only). "Satellite" roots (deforming roots other than the device root, e.g. the Quaternius feet that
// hang off the armature) either take their sample placement too (the checker's rule) or, when
// attached, follow their anchor joint rigidly as in the bind pose (what live mode can do).
//
// Objective of a device pose against the sample pose (dimensionless; docs/reduction.md):
//   E = sum_j w_j ( |p_j - p^_j|^2 + mu * sum_k |m_jk - m^_jk|^2 ) / D^2
// with w_j the node weights normalised to sum 1, p_j joint world positions, m_jk = world_j * v_jk two
// marker points per node off the bone axis (so twist is seen), mu the marker weight, D the bind diagonal.
// Position error (the checker's metric): sqrt(mean over deforming joints of |p_j - p^_j|^2) / D.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/rig/forward_kinematics.h"
#include "core/rig/pose.h"
#include "core/rig/skeleton.h"

namespace tangible {

struct ErrorModelOptions {
  double marker_length = 0.05;  // marker distance from its node, fraction of the bind diagonal
  double marker_weight = 0.5;   // mu: weight of each marker relative to its node
  bool attach_satellites = true;  // objective: satellite roots follow their anchor (else the sample)
};

struct ErrorModel {
  double diagonal = 0.0;            // D: bind diagonal of all joints, file units
  std::vector<double> weight;       // #J normalised node weights (sum 1); 0 = not in the objective
  std::vector<uint8_t> deforming;   // #J joints measured by the position error
  std::vector<std::array<Eigen::Vector3d, 2>> markers;  // #J marker offsets v_jk in joint j's local frame
  double marker_weight = 0.5;
  bool attach_satellites = true;
  int device_root = -1;             // the root joint whose subtree holds the device
  std::vector<int> anchor;          // #J: for satellite roots the joint they follow, else -1
  Matrix4dVector anchor_offset;     // #J: bind_world(anchor)^-1 * bind_world(root) (identity if none)
  std::vector<int> order;           // evaluation order: every joint after its parent and its anchor
};

// Inputs: skeleton; node_weights #J raw weights (node_weights.h); options.
ErrorModel make_error_model(const Skeleton& skeleton, const std::vector<double>& node_weights,
                            const ErrorModelOptions& options = {});

// World matrices of the device pose (see top). local_rotations: #J local rotations (used for non-root
// joints; roots take the sample's placement). attach: satellites follow their anchors.
void device_pose_world(const Skeleton& skeleton, const ErrorModel& model, const Pose& sample,
                       const std::vector<Eigen::Quaterniond>& local_rotations, bool attach, Matrix4dVector& world);

// E of a device pose against the sample pose, both as world matrices (#J each).
double pose_objective(const ErrorModel& model, const Matrix4dVector& device, const Matrix4dVector& sample);

// The checker's position error, both as world matrices (#J each).
double position_error(const ErrorModel& model, const Matrix4dVector& device, const Matrix4dVector& sample);

// The sample pose's own local rotations (#J).
std::vector<Eigen::Quaterniond> local_rotations_of(const Pose& pose);
// Bind local rotations (#J): the rotation of every bone without a joint.
std::vector<Eigen::Quaterniond> bind_rotations(const Skeleton& skeleton);

}  // namespace tangible
