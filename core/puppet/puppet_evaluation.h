// puppet_evaluation: the paper's posing task, automated (issue 14, `tangible pose-eval`).
//
// For every plan sample, leave-one-out: the targets are the held-out pose's world positions of the puppet's
// effectors (puppet_effectors.h); every solve starts from the bind pose (the sample's local translations and
// scales, bind rotations) with every root placed from the held-out sample (as the plan's metric does), and
// the interpolator is built without the held-out sample. Reported, as the plan's position error (RMS over
// deforming joints of the joint distance to the held-out pose, / bind diagonal):
//   start    the start pose;
//   ik       device IK: the device's joints free, every other bone rigid (bind);
//   ik_fill  the puppet's solver (issue 27; PuppetIk): the device IK with the pose-space fill inside the
//            solve and the pose space's keys (without the held-out sample) as its example starts, then the
//            residual stage (every bone above an effector free, the fill held, regularised toward the
//            filled pose), soft joint limits from the other samples (puppet_limits.h), and the full-IK
//            guard (a full IK of the same bones from the start, kept when it reaches better); its settings
//            (displacement weight, limit weight, example starts) chosen per held-out sample by an inner
//            leave-one-out over the other samples only (puppet_choice.h: nested, no constant fitted to a
//            corpus);
//   full_ik  every deforming bone free, no fill (a generic IK): same targets, start, solver,
//            regularisation (weight and displacement weight) and iteration cap; no pose space, so no
//            example starts.
// remaining = ik_fill / start (the paper's user study: 21.7% with the physical device in 130 s).
// One-effector variant (the single drag): the same solves with one target only, the effector whose
// held-out position is farthest from where the start pose has it (ik_fill_one, full_ik_one).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/device/plan.h"
#include "core/pose_space/pose_interpolator.h"
#include "core/puppet/puppet_choice.h"
#include "core/puppet/puppet_ik.h"
#include "core/rig/rig.h"

namespace tangible {

struct PoseEvalSample {
  int clip = -1;
  std::string clip_name;
  double time = 0.0;                                           // seconds
  double start = 0.0, ik = 0.0, ik_fill = 0.0, full_ik = 0.0;  // position errors (fraction of D)
  int targets = 0;                                             // effector targets given
  int one_effector = -1;                                       // the one-effector variant's (effector index)
  double ik_fill_one = 0.0, full_ik_one = 0.0;                 // its position errors
  bool full_ik_kept = false;                                   // ik_fill: the guard's full IK was kept
  double displacement_weight = 0.0, limit_weight = 0.0;        // ik_fill's settings (nested choice)
  int example_starts = 0;
};

struct PoseEvalTotals {
  double start = 0.0, ik = 0.0, ik_fill = 0.0, full_ik = 0.0;  // RMS over samples
  double remaining = 0.0;                                      // ik_fill / start
  double ik_fill_one = 0.0, full_ik_one = 0.0;                 // RMS over samples
  double remaining_one = 0.0;                                  // ik_fill_one / start
};

struct PoseEvalResult {
  std::vector<PoseEvalSample> samples;  // plan order
  PoseEvalTotals total;
  int effectors = 0;      // targets per sample
  int device_joints = 0;  // unknowns of ik / ik_fill (x3)
  int free_bones = 0;     // unknowns of full_ik (x3)
  std::string method;     // the interpolator used for ik_fill
  // The choice made once from all samples (what the mouse puppet uses), and its cost (seconds).
  PuppetSolverChoice choice;
  double choice_seconds = 0.0;  // CPU seconds
};

// Builds the fill for one held-out sample: an interpolator over `samples` (which do not include it).
// Default (empty function): default_pose_interpolator() built on the samples as given.
using PoseEvalInterpolatorFactory =
    std::function<Result<std::unique_ptr<PoseInterpolator>>(const PoseSpaceSamples& samples)>;

struct PoseEvalOptions {
  IkOptions ik{.max_iterations = 50, .regularization = 1e-4, .stop_error = 1e-6, .relative_tolerance = 1e-10};
  PoseEvalInterpolatorFactory interpolator;
  PuppetChoiceOptions choice;  // the grid of the nested choice (one candidate: no choice)
};

// Errors: make_retarget's, pose_space_samples', the interpolator's, a plan with fewer than 2 samples or no
// effector.
Result<PoseEvalResult> evaluate_puppet_posing(const Rig& rig, const Plan& plan,
                                              const PoseEvalOptions& options = {});

}  // namespace tangible
