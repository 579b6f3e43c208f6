#include "core/rig/sample_poses.h"

#include <cmath>

#include "core/rig/clip_sampling.h"
#include "core/rig/distinct_poses.h"
#include "core/rig/forward_kinematics.h"
#include "core/rig/morphing.h"

namespace tangible {

bool near_duplicate(const Pose& a, const Pose& b, const DuplicateThresholds& thresholds) {
  if (a.local.size() != b.local.size() || a.weights.size() != b.weights.size()) return false;
  for (size_t m = 0; m < a.weights.size(); ++m)
    if (!(std::abs(a.weights[m] - b.weights[m]) < thresholds.weight)) return false;
  // angle(qa, qb) < r  <=>  |qa . qb| > cos(r / 2) for unit quaternions: no trigonometry per joint.
  const double min_dot = std::cos(0.5 * thresholds.rotation);
  const double t2 = thresholds.translation * thresholds.translation;
  for (size_t j = 0; j < a.local.size(); ++j) {
    const Trs& x = a.local[j];
    const Trs& y = b.local[j];
    if (std::abs(x.rotation.normalized().coeffs().dot(y.rotation.normalized().coeffs())) <= min_dot) return false;
    if ((x.translation - y.translation).squaredNorm() >= t2) return false;
    if ((x.scale - y.scale).cwiseAbs().maxCoeff() >= thresholds.scale) return false;
  }
  return true;
}

std::vector<SamplePose> sample_poses(const Skeleton& skeleton, const std::vector<Clip>& clips,
                                     const DuplicateThresholds& thresholds, int* dropped,
                                     const std::vector<MorphGroup>& morphs) {
  DistinctPoses kept(thresholds);  // the pairwise result, through a grid over pose features
  int dropped_count = 0;
  const Pose base = default_pose(skeleton);
  std::vector<size_t> cursors;  // per track of the clip: key times increase, so each search starts where it was
  for (size_t c = 0; c < clips.size(); ++c) {
    cursors.clear();
    for (double t : clips[c].key_times) {
      SamplePose s;
      s.clip = static_cast<int>(c);
      s.time = t;
      sample_clip(clips[c], t, base, s.pose, cursors);
      if (!morphs.empty()) sample_clip_weights(morphs, clips[c], t, s.pose.weights);
      if (!kept.add(std::move(s))) ++dropped_count;
    }
  }
  if (dropped) *dropped = dropped_count;
  return kept.take();
}

}  // namespace tangible
