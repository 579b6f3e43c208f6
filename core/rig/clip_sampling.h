// clip_sampling: evaluates a Clip at a time, over a base pose (normally the skeleton's default pose, the
// "rest" that glTF clips play over). Per the glTF 2.0 spec (Appendix C): times are clamped to the key
// range; LINEAR lerps translation/scale and slerps rotation along the shorter arc; STEP holds the value of
// the last key at or before t; CUBICSPLINE is the Hermite spline with tangents scaled by the key interval.
// Rotation results are unit quaternions.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/rig/clip.h"
#include "core/rig/pose.h"
#include "core/rig/skeleton.h"

namespace tangible {

// Value of one track at time t (seconds): xyz for translation/scale (w = 0), a unit quaternion stored
// (x, y, z, w) for rotation. The track must have at least one key.
Eigen::Vector4d sample_track(const Track& track, double t);
// The same value, with a search hint for a track sampled at increasing times: *cursor (in/out, any value
// to start; 0 is a good one) is the key interval the last call used. The result does not depend on it.
Eigen::Vector4d sample_track(const Track& track, double t, size_t* cursor);

// Inputs:  base  #J local transforms the clip plays over (joints without a track keep theirs)
//          clip  tracks with joint indices < #J
//          t     seconds (clamped to each track's key range)
// Output:  pose  #J local transforms (resized)
void sample_clip(const Clip& clip, double t, const Pose& base, Pose& pose);
// The same pose, with one search hint per track (sample_track above; resized to #tracks when it is not).
void sample_clip(const Clip& clip, double t, const Pose& base, Pose& pose, std::vector<size_t>& cursors);

// The clip at time t over the skeleton's default pose.
Pose sample_clip(const Skeleton& skeleton, const Clip& clip, double t);

}  // namespace tangible
