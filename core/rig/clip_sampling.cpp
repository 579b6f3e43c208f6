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

// The terms of the spherical interpolation from unit a (u = 0) to unit b (u = 1) along the shorter arc
// that do not depend on u: a track sampled many times between the same two keys computes them once.
struct SlerpTerms {
  Eigen::Vector4d a, b;  // normalised, b on a's side
  double d, theta, s;    // a . b, the angle acos(d) and its sine
};

SlerpTerms slerp_terms(const Eigen::Vector4d& a_in, const Eigen::Vector4d& b_in) {
  SlerpTerms k{normalised(a_in), normalised(b_in), 0.0, 0.0, 0.0};
  k.d = k.a.dot(k.b);
  if (k.d < 0.0) {
    k.b = -k.b;
    k.d = -k.d;
  }
  k.theta = std::acos(std::min(k.d, 1.0));
  k.s = std::sin(k.theta);
  return k;
}

Eigen::Vector4d slerp(const SlerpTerms& k, double u) {
  // At a key (u = 0, each track's own keys are among the clip's key times) the formula below gives a
  // exactly; skip its sines.
  if (u == 0.0 && k.b.allFinite()) return normalised(k.a);
  if (k.d > 1.0 - 1e-12) return normalised((1.0 - u) * k.a + u * k.b);
  return normalised((std::sin((1.0 - u) * k.theta) / k.s) * k.a + (std::sin(u * k.theta) / k.s) * k.b);
}

}  // namespace

Eigen::Vector4d sample_track(const Track& track, double t) { return sample_track(track, t, nullptr); }

Eigen::Vector4d sample_track(const Track& track, double t, TrackCursor* cursor) {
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
    if (cursor && holds(cursor->interval)) i = cursor->interval;
    else if (cursor && holds(cursor->interval + 1)) i = cursor->interval + 1;
    else i = static_cast<size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
    if (cursor) cursor->interval = i;
    const double t0 = times[i], dt = times[i + 1] - t0;
    const double u = (t - t0) / dt;
    switch (track.interpolation) {
      case Interpolation::kStep:
        out = key(i);
        break;
      case Interpolation::kLinear:
        if (!rotation) {
          out = (1.0 - u) * key(i) + u * key(i + 1);
        } else if (cursor) {  // the interval's terms, kept in the cursor for the next time in it
          if (cursor->slerp_key != &key(i)) {
            const SlerpTerms k = slerp_terms(key(i), key(i + 1));
            cursor->slerp_key = &key(i);
            cursor->a = k.a, cursor->b = k.b, cursor->d = k.d, cursor->theta = k.theta, cursor->s = k.s;
          }
          out = slerp(SlerpTerms{cursor->a, cursor->b, cursor->d, cursor->theta, cursor->s}, u);
        } else {
          out = slerp(slerp_terms(key(i), key(i + 1)), u);
        }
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
  std::vector<TrackCursor> cursors;
  sample_clip(clip, t, base, pose, cursors);
}

void sample_clip(const Clip& clip, double t, const Pose& base, Pose& pose, std::vector<TrackCursor>& cursors) {
  if (cursors.size() != clip.tracks.size()) cursors.assign(clip.tracks.size(), TrackCursor{});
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
