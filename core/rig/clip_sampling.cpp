#include "core/rig/clip_sampling.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "core/rig/forward_kinematics.h"

namespace tangible {
namespace {

Eigen::Vector4d normalised(const Eigen::Vector4d& q) {
  const double n = q.norm();
  return n > 1e-12 ? Eigen::Vector4d(q / n) : Eigen::Vector4d(0, 0, 0, 1);
}

// Spherical interpolation from unit a (u = 0) to unit b (u = 1) along the shorter arc.
Eigen::Vector4d slerp(const Eigen::Vector4d& a_in, const Eigen::Vector4d& b_in, double u) {
  const Eigen::Vector4d a = normalised(a_in);
  Eigen::Vector4d b = normalised(b_in);
  double d = a.dot(b);
  if (d < 0.0) {
    b = -b;
    d = -d;
  }
  // At a key (u = 0, each track's own keys are among the clip's key times) the formula below gives a
  // exactly; skip its acos and sines.
  if (u == 0.0 && b.allFinite()) return normalised(a);
  if (d > 1.0 - 1e-12) return normalised((1.0 - u) * a + u * b);
  const double theta = std::acos(std::min(d, 1.0));
  const double s = std::sin(theta);
  return normalised((std::sin((1.0 - u) * theta) / s) * a + (std::sin(u * theta) / s) * b);
}

}  // namespace

Eigen::Vector4d sample_track(const Track& track, double t) { return sample_track(track, t, nullptr); }

Eigen::Vector4d sample_track(const Track& track, double t, size_t* cursor) {
  const auto& times = track.times;
  assert(!times.empty());
  const bool cubic = track.interpolation == Interpolation::kCubicSpline;
  const bool rotation = track.path == TrackPath::kRotation;
  auto key = [&](size_t i) -> const Eigen::Vector4d& { return track.values[cubic ? 3 * i + 1 : i]; };
  Eigen::Vector4d out;
  if (times.size() == 1 || t <= times.front()) {
    out = key(0);
  } else if (t >= times.back()) {
    out = key(times.size() - 1);
  } else {
    // times[i] <= t < times[i + 1]: the hinted interval or the next one, else a binary search (the same i:
    // the last key at or before t).
    auto holds = [&](size_t i) { return i < times.size() - 1 && times[i] <= t && t < times[i + 1]; };
    size_t i = 0;
    if (cursor && holds(*cursor)) i = *cursor;
    else if (cursor && holds(*cursor + 1)) i = *cursor + 1;
    else i = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
    if (cursor) *cursor = i;
    const double t0 = times[i], dt = times[i + 1] - t0;
    const double u = (t - t0) / dt;
    switch (track.interpolation) {
      case Interpolation::kStep:
        out = key(i);
        break;
      case Interpolation::kLinear:
        out = rotation ? slerp(key(i), key(i + 1), u) : Eigen::Vector4d((1.0 - u) * key(i) + u * key(i + 1));
        break;
      case Interpolation::kCubicSpline: {
        // p(u) = h00 v_i + h10 dt b_i + h01 v_i+1 + h11 dt a_i+1 (b: out-tangent, a: in-tangent)
        const double u2 = u * u, u3 = u2 * u;
        const Eigen::Vector4d& v0 = track.values[3 * i + 1];
        const Eigen::Vector4d& b0 = track.values[3 * i + 2];
        const Eigen::Vector4d& v1 = track.values[3 * (i + 1) + 1];
        const Eigen::Vector4d& a1 = track.values[3 * (i + 1)];
        out = (2 * u3 - 3 * u2 + 1) * v0 + dt * (u3 - 2 * u2 + u) * b0 + (-2 * u3 + 3 * u2) * v1 +
              dt * (u3 - u2) * a1;
        break;
      }
    }
  }
  if (rotation) return normalised(out);
  out.w() = 0.0;
  return out;
}

void sample_clip(const Clip& clip, double t, const Pose& base, Pose& pose) {
  std::vector<size_t> cursors;
  sample_clip(clip, t, base, pose, cursors);
}

void sample_clip(const Clip& clip, double t, const Pose& base, Pose& pose, std::vector<size_t>& cursors) {
  if (cursors.size() != clip.tracks.size()) cursors.assign(clip.tracks.size(), 0);
  pose.local = base.local;
  for (size_t k = 0; k < clip.tracks.size(); ++k) {
    const Track& track = clip.tracks[k];
    if (track.times.empty() || track.joint < 0 || track.joint >= static_cast<int>(pose.local.size())) continue;
    const Eigen::Vector4d v = sample_track(track, t, &cursors[k]);
    Trs& trs = pose.local[track.joint];
    switch (track.path) {
      case TrackPath::kTranslation: trs.translation = v.head<3>(); break;
      case TrackPath::kScale: trs.scale = v.head<3>(); break;
      case TrackPath::kRotation: trs.rotation = Eigen::Quaterniond(v.w(), v.x(), v.y(), v.z()); break;
    }
  }
}

Pose sample_clip(const Skeleton& skeleton, const Clip& clip, double t) {
  Pose pose;
  sample_clip(clip, t, default_pose(skeleton), pose);
  return pose;
}

}  // namespace tangible
