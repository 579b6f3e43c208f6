// pose_fit: the device pose that best reaches one sample pose (paper appendix B).
//
// Given which bones carry a joint ("driven"), minimises the objective of pose_error.h over the driven
// bones' local rotations by Gauss-Newton with exponential-map updates R <- R exp([w]x), an analytic
// Jacobian, Levenberg damping when a step fails to descend, the stopping rule of Eq. (15) and an
// iteration cap. Bones without a joint keep their bind rotation. The start is the sample's own local
// rotations (or `initial`).
//
// The hot loop works on a compressed tree: bones without a joint are folded into constant offsets
// between driven bones, and each evaluation is forward kinematics of positions over the driven
// rotations only, with no allocation after the first call on a thread.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/device/kit.h"
#include "core/reduction/pose_error.h"
#include "core/rig/pose.h"
#include "core/rig/skeleton.h"

namespace tangible {

// A sample pose prepared for fitting: its targets and its local matrices with bind rotations.
struct SampleTargets {
  const Pose* pose = nullptr;   // the sample (not owned)
  bool attach = true;           // satellites follow their anchors (model.anchor)
  Matrix4dVector sample_world;  // #J world matrices of the sample pose (satellites per `attach`)
  Matrix4dVector bind_rotated;  // #J local T * R_bind * S with the sample's T and S
  Matrix4dVector root_world;    // #J for roots: world from the sample; identity otherwise
};

SampleTargets make_sample_targets(const Skeleton& skeleton, const ErrorModel& model, const Pose& sample,
                                  bool attach);

// Joint parts that cannot take every rotation (kit.h JointType): the local rotation of bone bones[k] is
// q = pre[k] * R * post[k] (plan.h) with R restricted to what `type` reaches (joint_limits.h).
struct JointReach {
  JointType type;
  std::vector<int> bones;                // skeleton joints driven by a restricted part
  std::vector<Eigen::Quaterniond> pre;   // same size as bones
  std::vector<Eigen::Quaterniond> post;  // same size as bones
};

struct PoseFitOptions {
  int max_iterations = 40;            // accepted or rejected steps
  double relative_tolerance = 1e-6;   // Eq. (15): |E_k+1 - E_k| <= |E_k+1| rel + abs
  double absolute_tolerance = 1e-12;  // Eq. (15)'s absolute term in our normalised units
  bool general_jacobian = false;      // always the per-point Jacobian (tests compare it with the moment form)
  // Optional (not owned): restricted joints. Each Gauss-Newton step is followed by the projection of
  // their rotations onto what the joint reaches, and a step counts only if the projected pose descends
  // (a projected Gauss-Newton: the optimum within the end stops for the usual, mildly active limits).
  const JointReach* reach = nullptr;
};

struct PoseFitResult {
  double objective = 0.0;          // E at the end (pose_error.h), dimensionless
  double initial_objective = 0.0;  // E at the start
  int iterations = 0;
  bool converged = false;  // Eq. (15) met before the cap
};

// Inputs:  skeleton, model; targets from make_sample_targets for this sample;
//          driven   #J flags: 1 = the bone's local rotation is free (roots are never free: the sample
//                   places them); initial: optional #J start rotations (default: the sample's)
// Outputs: local_rotations (optional) #J device-reached local rotations: fitted for driven bones,
//          bind rotations for all others (roots included).
PoseFitResult fit_pose(const Skeleton& skeleton, const ErrorModel& model, const SampleTargets& targets,
                       const std::vector<uint8_t>& driven, const PoseFitOptions& options = {},
                       std::vector<Eigen::Quaterniond>* local_rotations = nullptr,
                       const std::vector<Eigen::Quaterniond>* initial = nullptr);

}  // namespace tangible
