// pose_space_choice: the pose-space configuration of one character, chosen by leave-one-out on the samples
// it is given (issue 17; docs/pose-space.md "auto"). A configuration is an interpolator (which weights the
// samples get at a device pose) and, per joint, the values it blends there: one of the candidate value
// sets of the samples' measuring data (pose_space_measure.h: refit:leaves, refit:all, sample) or none (the
// joint keeps its rest rotation, as a bone between device joints does under "leaves").
//
// How: for each candidate interpolator, the weights every sample gets when each other sample is held out
// (the interpolator built without it and queried at its key; weights depend on the keys only, so one
// pass serves every value set). Blending each value set with those weights predicts every held-out pose
// (sign-aligned over the samples the held-out interpolator is built from, rotation_blend_reference, so
// that the prediction is the interpolator's own output, bit for bit up to summation order);
// its position error against the true pose (interp-eval's metric) scores the configuration. Whole
// configurations are scored first (METHOD:refit:leaves, :refit:all, :sample:all, :sample:leaves); then,
// from the best, each joint's values are changed to the option that lowers the summed squared
// leave-one-out error the most (coordinate descent, parents first, a few sweeps): "all" where it helps,
// "leaves" (rest) where it hurts, per joint.
//
// Nesting: only the samples given are used, and PoseSpaceSamples::measure_index says which of the
// measuring data's samples those are: a choice made from without_sample(s, i) never reads sample i.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/pose_space/pose_interpolator.h"
#include "core/pose_space/pose_space_samples.h"

namespace tangible {

struct PoseSpaceChoiceOptions {
  // Interpolators tried (make_pose_interpolator names). "rbf-smooth-L" is the linear RBF with a
  // regulariser L times its largest kernel entry (smoothing: it does not pass through the samples); the
  // leave-one-out picks L like any other candidate (cross-validated regularisation).
  std::vector<std::string> interpolators = {"rbf", "rbf-gaussian", "idw", "rbf-smooth-0.01",
                                            "rbf-smooth-0.1"};
  bool per_joint = true;  // refine the best whole configuration joint by joint
  int sweeps = 2;         // passes of the per-joint refinement
  // A per-joint change is taken only if it lowers the summed squared error by this fraction of it (guards
  // against changes that fit noise of the held-out measurement).
  double min_gain = 1e-4;
};

struct PoseSpaceCandidateError {
  std::string label;       // e.g. "rbf:refit:all"
  double loo_error = 0.0;  // RMS over the given samples of the leave-one-out position error
};

struct PoseSpaceChoice {
  std::string label;   // the chosen configuration: "METHOD:refit:all" etc. or "METHOD:per-joint"
  std::string method;  // its interpolator (make_pose_interpolator name)
  // RMS over the given samples of the chosen configuration's leave-one-out position error (fraction of
  // the bind diagonal, as the plan's position_error). false `measured`: too few samples or no measuring
  // data, nothing was chosen (the given values with "rbf").
  double loo_error = 0.0;
  bool measured = false;
  std::vector<PoseSpaceCandidateError> candidates;  // every configuration scored, in scoring order
  // #J index into measure->sources of the values each joint is given; -1 = none (rest, or controlled).
  std::vector<int> joint_source;
  // Largest angle (radians) between the built interpolator's output at a given sample's key and the value
  // it was given there, over filled joints: rounding for interpolating methods, the smoothing residual
  // for "rbf-smooth-L".
  double sample_residual = 0.0;
  // The chosen method smooths (pose_interpolator_smooths): the leave-one-out may prefer a regularised RBF
  // that does not pass through the samples; then sample_residual is its stated residual, else it is
  // rounding (below 1e-6).
  bool smoothing = false;
  PoseSpaceSamples data;                           // what `interpolator` was built from (no measuring data)
  std::shared_ptr<PoseInterpolator> interpolator;  // built, ready to query
};

// Inputs:  samples with measuring data (pose_space_samples() with default options); any subset of them
//          (without_sample) for nested leave-one-out.
// Errors:  validate_measure(samples); an unknown interpolator in options; an interpolator that fails to build
//          (naming it and the held-out sample).
Result<PoseSpaceChoice> choose_pose_space(const PoseSpaceSamples& samples,
                                          const PoseSpaceChoiceOptions& options = {});

// The choice behind an "auto" interpolator (pose_space_auto.h); nullptr for any other interpolator or
// before a successful build.
const PoseSpaceChoice* pose_space_choice_of(const PoseInterpolator& interpolator);

}  // namespace tangible
