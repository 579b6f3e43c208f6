// puppet_limits: joint limits of the mouse puppet from the character's own sample poses (issue 27).
//
// Per joint j (not a root), the limit is a box on g_j = log(R_bind_j^-1 R_j), the joint's local rotation
// relative to its bind rotation as a rotation vector in the joint's bind frame (radians): per axis, the
// range [min, max] the sample poses cover, widened on each side by the joint's margin. The margin is
// chosen from the data by leave-one-out: the largest amount by which one sample lies outside the box of
// the others (max - second max, second min - min, over the three axes), so that every sample would have
// been inside the margin had it been left out. A joint that never moves in the samples has a box of
// width 0: the solve keeps it (softly) at its bind rotation.
//
// Device joints also get the kit's end stops (kit.h JointType: an angle it lacks, or a range of one): the
// bone's rotation q = pre R post (retarget.h) is out of the stops when R is not reachable; its stop excess
// is the rotation vector from the nearest reachable rotation R_r (reachable_joint_rotation) to R, taken
// into the bone's local frame: post^-1 log(R_r^-1 R) (radians; a local turn w moves R by post w). The
// default kit's joints are endless: no stops.
//
// The solve (PuppetIk, IkOptions::limit_weight) penalises limit_weight * (|excess|^2 + |stop excess|^2)
// per free joint, excess = how far g lies outside the box per axis (radians; 0 inside): soft limits.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <span>
#include <vector>

#include "core/device/kit.h"
#include "core/device/retarget.h"
#include "core/rig/skeleton.h"

namespace tangible {

// The end stops of the device joint that drives a bone: q_bone = pre * R * post (retarget.h), R within
// `type`'s angles.
struct PuppetDeviceStop {
  Eigen::Quaterniond pre = Eigen::Quaterniond::Identity(), post = Eigen::Quaterniond::Identity();
  JointType type;
};

struct PuppetJointLimits {
  std::vector<uint8_t> limited;          // #J: 1 = the joint has a box (empty vector: no limits at all)
  std::vector<Eigen::Vector3d> low;      // #J lower bound of g per axis (radians, margin included)
  std::vector<Eigen::Vector3d> high;     // #J upper bound of g per axis (radians, margin included)
  std::vector<double> margin;            // #J the margin chosen for the joint (radians)
  std::vector<Eigen::Quaterniond> bind;  // #J bind local rotations (g is measured from them)
  std::vector<int> stop;                 // #J index into stops of the joint's device stop, -1 (empty: none)
  std::vector<PuppetDeviceStop> stops;
  bool empty() const { return limited.empty(); }
};

// Inputs:  skeleton; sample_rotations #S x #J local rotations of each sample pose (PoseSpaceSamples::
//          values, Rig::samples). Fewer than 2 samples: no limits (empty).
PuppetJointLimits puppet_joint_limits(const Skeleton& skeleton,
                                      std::span<const std::vector<Eigen::Quaterniond>> sample_rotations);

// Adds the kit's end stops of every device joint (the retarget's bones) when the kit's joint type is
// restricted (JointType::unrestricted() false); nothing for endless joints. Empty limits (fewer than 2
// samples) become limits without boxes (limited 0) that hold the stops only.
void puppet_add_device_stops(PuppetJointLimits& limits, const Skeleton& skeleton, const Retarget& retarget,
                             const JointType& type);

// g of rotation r for joint j (see above).
Eigen::Vector3d puppet_limit_coordinates(const PuppetJointLimits& limits, int joint,
                                         const Eigen::Quaterniond& r);
// Per axis, how far g lies outside joint j's box (radians; 0 inside, or for an unlimited joint); the sign
// says which side (positive: above the high bound).
Eigen::Vector3d puppet_limit_excess(const PuppetJointLimits& limits, int joint, const Eigen::Quaterniond& r);

// The stop excess of rotation r for joint j (see above; 0 within the stops or for a joint without any).
Eigen::Vector3d puppet_stop_excess(const PuppetJointLimits& limits, int joint, const Eigen::Quaterniond& r);
// The larger of |excess|_inf and |stop excess|_inf (radians): how far r lies outside j's limits.
double puppet_limit_violation(const PuppetJointLimits& limits, int joint, const Eigen::Quaterniond& r);

}  // namespace tangible
