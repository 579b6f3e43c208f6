// puppet_choice: the mouse puppet's solver settings chosen for one character by leave-one-out on its own
// sample poses (issue 27): no constant fitted to a corpus.
//
// What is chosen: IkOptions::displacement_weight (kappa, how much more a radian of a joint that carries
// much of the body costs), IkOptions::limit_weight (the soft joint limits: off, or on) and
// IkOptions::example_starts (0 or the given number), over the grid of PuppetChoiceOptions.
// How: each of up to max_held_out given samples i (evenly spaced) is held out in turn; its effectors'
// world positions are the targets; the
// solve (the puppet's: pose-space stage with the fill, residual stage, full-IK guard) starts from the
// sample's translations with bind rotations (roots as in the sample, as pose-eval does); the fill is
// built without sample i (the factory), its example starts and the joint limits come from the other
// samples only. Each candidate's score is the RMS over held-out samples of the position error (RMS over
// deforming joints of the joint distance to the held-out pose / bind diagonal, the plan's metric); the
// lowest wins (ties: the earlier candidate). Nesting: only the samples given are read, so a choice made
// inside an outer leave-one-out (pose-eval) never sees the outer held-out sample.
// Cost: H = min(#S, max_held_out) interpolator builds plus H x #candidates solves (docs/puppet.md gives
// the measured seconds).
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/pose_space/pose_interpolator.h"
#include "core/pose_space/pose_space_samples.h"
#include "core/puppet/puppet_ik.h"
#include "core/rig/pose.h"
#include "core/rig/skeleton.h"

namespace tangible {

struct PuppetChoiceOptions {
  std::vector<double> displacement_weights = {0.0, 50.0, 300.0};
  std::vector<double> limit_weights = {0.0, 1.0, 10.0};
  std::vector<int> example_starts = {4};
  // At most this many samples are held out in turn (evenly spaced over the given ones; all when fewer):
  // bounds the cost on characters with many samples (the corpus rigs' plans keep 64).
  int max_held_out = 12;
};

struct PuppetChoiceCandidate {
  double displacement_weight = 0.0;
  double limit_weight = 0.0;
  int example_starts = 0;
  double loo_error = 0.0;  // RMS over the held-out samples (fraction of D)
};

struct PuppetSolverChoice {
  IkOptions options;  // the base options with the chosen settings
  double loo_error = 0.0;
  bool measured = false;  // false: fewer than 3 samples or one candidate, the base options kept
  int held_out = 0;       // how many samples were held out in turn
  std::vector<PuppetChoiceCandidate> candidates;  // grid order
};

// Builds the fill without sample `left_out` (an index into the given samples).
using PuppetChoiceFillFactory = std::function<Result<std::unique_ptr<PoseInterpolator>>(int left_out)>;

struct PuppetChoiceInputs {
  const Skeleton* skeleton = nullptr;
  double diagonal = 1.0;                      // bind diagonal (file units)
  const PoseSpaceSamples* samples = nullptr;  // keys (example starts) and values (limits) of #S samples
  std::span<const Pose> poses;                // #S the sample poses (truth and start translations)
  std::vector<int> free_joints;               // the device's joints (PuppetIk::set_free)
  std::vector<int> residual_joints;           // PuppetIk::set_residual
  std::vector<int> effectors;                 // target joints
  PuppetChoiceFillFactory fill;               // the fill per held-out sample
  // The device joints' end stops (puppet_add_device_stops; none without a retarget).
  const Retarget* retarget = nullptr;
  JointType device_joint;
};

// Errors: missing inputs, #poses != #samples, the factory's and PuppetIk's errors.
Result<PuppetSolverChoice> choose_puppet_solver(const PuppetChoiceInputs& inputs, const IkOptions& base,
                                                const PuppetChoiceOptions& options = {});

// The limits from the samples' values (puppet_joint_limits over PoseSpaceSamples::values), and the device
// joints' end stops when a retarget is given (puppet_add_device_stops with the kit's joint type).
PuppetJointLimits puppet_sample_limits(const Skeleton& skeleton, const PoseSpaceSamples& samples,
                                       const Retarget* retarget = nullptr,
                                       const JointType& device_joint = {});

// Every joint strictly above one of `targets` that is not a root and (when the skeleton says) deforms: the
// bones a full IK of the targets moves (PuppetIk::set_residual).
std::vector<int> puppet_bones_above(const Skeleton& skeleton, std::span<const int> targets);

// RMS over deforming joints of |a_j - b_j| / diagonal (world matrices; the plan's position error).
double puppet_pose_distance(const Skeleton& skeleton, const Matrix4dVector& a, const Matrix4dVector& b,
                            double diagonal);

}  // namespace tangible
