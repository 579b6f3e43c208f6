// sample_poses: the rig's sample poses, one per distinct key time of each clip (the clip sampled at that
// time over the default pose), without near-duplicates. Used by the reduction and by pose-space
// interpolation.
#pragma once

#include <vector>
#include <numbers>

#include "core/rig/clip.h"
#include "core/rig/morph_targets.h"
#include "core/rig/pose.h"
#include "core/rig/skeleton.h"

namespace tangible {

// Two poses are near-duplicates when, at EVERY joint, the local rotations differ by less than `rotation`
// (radians, sign-invariant angle), the local translations by less than `translation` (file units: the
// importer passes a fraction of the bind diagonal) and the local scales by less than `scale` (max abs
// component difference, unitless), and every morph weight by less than `weight` (Pose::weights; poses
// whose weights differ in count, e.g. one empty, are never duplicates unless both are empty).
struct DuplicateThresholds {
  double rotation = 0.5 * std::numbers::pi / 180.0;
  double translation = 1e-3;
  double scale = 1e-3;
  double weight = 1e-3;
};

bool near_duplicate(const Pose& a, const Pose& b, const DuplicateThresholds& thresholds);

// Inputs:  skeleton  #J joints (its default pose is what clips play over)
//          clips     each with sorted key_times (and weight tracks naming groups of `morphs`)
//          morphs    the rig's morph groups (SkinnedMesh::morphs); empty: poses carry no weights
// Output:  samples in clip order then time order, each pose with #M weights (morphing.h
//          sample_clip_weights) when there are morphs; a pose that is a near-duplicate of any EARLIER kept
//          sample (of any clip) is dropped and counted in *dropped (may be null).
std::vector<SamplePose> sample_poses(const Skeleton& skeleton, const std::vector<Clip>& clips,
                                     const DuplicateThresholds& thresholds, int* dropped,
                                     const std::vector<MorphGroup>& morphs = {});

}  // namespace tangible
