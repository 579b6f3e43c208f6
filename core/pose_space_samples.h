// pose_space_samples: the data a pose interpolator is built from, taken from a device plan and the rig's
// sample poses. A plan sample is matched to the rig sample with the same clip and time; its key is the
// device pose the plan fitted for it, retargeted to the driven bones (core/retarget.h), and its value is
// the true sample pose's local rotation of every joint.
#pragma once

#include <vector>

#include "core/plan.h"
#include "core/pose.h"
#include "core/pose_interpolator.h"
#include "core/result.h"
#include "core/retarget.h"
#include "core/skeleton.h"

namespace tangible {

// Inputs:  plan, retarget (make_retarget(plan, skeleton)), skeleton, rig_samples (Rig::samples)
// Output:  #S = plan.samples.size() samples, in plan order; *rig_sample (optional) #S: the index into
//          rig_samples of each plan sample.
// Errors:  a plan sample with no rig sample of the same clip and time (|dt| <= 1e-6 s), device rotations
//          of the wrong size, sample poses with the wrong joint count.
Result<PoseSpaceSamples> pose_space_samples(const Plan& plan, const Retarget& retarget, const Skeleton& skeleton,
                                            const std::vector<SamplePose>& rig_samples,
                                            std::vector<int>* rig_sample = nullptr);

// The subset of `samples` without sample `left_out` (for leave-one-out).
PoseSpaceSamples without_sample(const PoseSpaceSamples& samples, int left_out);

}  // namespace tangible
