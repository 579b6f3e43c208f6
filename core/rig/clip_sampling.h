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
// For a track sampled at increasing times: where the last call was, so that the next one neither searches
// the keys again nor recomputes a rotation interval's slerp terms. One cursor per track, for as long as
// the track's keys do not change; any `interval` is allowed (a hint); the results do not depend on it.
struct TrackCursor {
  size_t interval = 0;  // the key interval [times[i], times[i + 1]) the last call used
  // The slerp terms (normalised keys, b on a's side, their dot, angle and its sine) of the LINEAR rotation
  // interval whose first key value is *slerp_key (null: none yet).
  const Eigen::Vector4d* slerp_key = nullptr;
  Eigen::Vector4d a, b;
  double d = 0, theta = 0, s = 0;
};

// The same value as sample_track(track, t), through the cursor (in/out; null: none).
Eigen::Vector4d sample_track(const Track& track, double t, TrackCursor* cursor);

// Inputs:  base  #J local transforms the clip plays over (joints without a track keep theirs)
//          clip  tracks with joint indices < #J
//          t     seconds (clamped to each track's key range)
// Output:  pose  #J local transforms (resized)
void sample_clip(const Clip& clip, double t, const Pose& base, Pose& pose);
// The same pose, through one cursor per track of this clip (TrackCursor above; set to #tracks fresh ones
// when its size is not #tracks; clear it before sampling another clip).
void sample_clip(const Clip& clip, double t, const Pose& base, Pose& pose, std::vector<TrackCursor>& cursors);

// The clip at time t over the skeleton's default pose.
Pose sample_clip(const Skeleton& skeleton, const Clip& clip, double t);

}  // namespace tangible
