#include "core/puppet/puppet_limits.h"

#include <algorithm>
#include <cmath>

#include "core/device/joint_limits.h"
#include "core/rig/forward_kinematics.h"
#include "core/rig/transform.h"

namespace tangible {

namespace {

// Limits that limit no joint yet, measured from the skeleton's bind rotations (every array sized).
PuppetJointLimits unlimited_at_bind(const Skeleton& skeleton) {
  PuppetJointLimits l;
  const int J = skeleton.joint_count();
  const Pose bind = bind_pose(skeleton);
  l.limited.assign(J, 0);
  l.low.assign(J, Eigen::Vector3d::Zero());
  l.high.assign(J, Eigen::Vector3d::Zero());
  l.margin.assign(J, 0.0);
  l.bind.resize(J);
  for (int j = 0; j < J; ++j) l.bind[j] = bind.local[j].rotation;
  return l;
}

}  // namespace

PuppetJointLimits puppet_joint_limits(const Skeleton& skeleton,
                                      std::span<const std::vector<Eigen::Quaterniond>> sample_rotations) {
  PuppetJointLimits l;
  const int J = skeleton.joint_count();
  const int S = static_cast<int>(sample_rotations.size());
  if (S < 2) return l;
  for (const auto& s : sample_rotations)
    if (static_cast<int>(s.size()) != J) return l;
  l = unlimited_at_bind(skeleton);
  std::vector<double> axis_values(S);
  for (int j = 0; j < J; ++j) {
    if (skeleton.parents[j] < 0) continue;  // roots are placed, not limited
    l.limited[j] = 1;
    Eigen::Vector3d lo, hi;
    double margin = 0.0;
    std::vector<Eigen::Vector3d> g(S);
    for (int s = 0; s < S; ++s) g[s] = puppet_limit_coordinates(l, j, sample_rotations[s][j]);
    for (int a = 0; a < 3; ++a) {
      for (int s = 0; s < S; ++s) axis_values[s] = g[s][a];
      std::sort(axis_values.begin(), axis_values.end());
      lo[a] = axis_values.front();
      hi[a] = axis_values.back();
      // Leave-one-out overshoot: the extreme sample held out lies this far outside the others' range.
      margin = std::max({margin, axis_values[S - 1] - axis_values[S - 2], axis_values[1] - axis_values[0]});
    }
    l.margin[j] = margin;
    l.low[j] = lo - Eigen::Vector3d::Constant(margin);
    l.high[j] = hi + Eigen::Vector3d::Constant(margin);
  }
  return l;
}

Eigen::Vector3d puppet_limit_coordinates(const PuppetJointLimits& limits, int joint,
                                         const Eigen::Quaterniond& r) {
  return rotation_log(limits.bind[joint].conjugate() * r);
}

Eigen::Vector3d puppet_limit_excess(const PuppetJointLimits& limits, int joint, const Eigen::Quaterniond& r) {
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  if (limits.empty() || joint < 0 || joint >= static_cast<int>(limits.limited.size()) ||
      !limits.limited[joint])
    return e;
  const Eigen::Vector3d g = puppet_limit_coordinates(limits, joint, r);
  for (int a = 0; a < 3; ++a) {
    if (g[a] > limits.high[joint][a]) e[a] = g[a] - limits.high[joint][a];
    if (g[a] < limits.low[joint][a]) e[a] = g[a] - limits.low[joint][a];
  }
  return e;
}

void puppet_add_device_stops(PuppetJointLimits& limits, const Skeleton& skeleton, const Retarget& retarget,
                             const JointType& type) {
  if (type.unrestricted()) return;
  const int J = skeleton.joint_count();
  if (limits.empty()) limits = unlimited_at_bind(skeleton);
  if (limits.stop.size() != static_cast<size_t>(J)) limits.stop.assign(J, -1);
  for (size_t d = 0; d < retarget.bones.size() && d < retarget.pre.size() && d < retarget.post.size(); ++d) {
    const int b = retarget.bones[d];
    if (b < 0 || b >= J) continue;
    limits.stop[b] = static_cast<int>(limits.stops.size());
    limits.stops.push_back({retarget.pre[d], retarget.post[d], type});
  }
}

Eigen::Vector3d puppet_stop_excess(const PuppetJointLimits& limits, int joint, const Eigen::Quaterniond& r) {
  if (joint < 0 || joint >= static_cast<int>(limits.stop.size()) || limits.stop[joint] < 0)
    return Eigen::Vector3d::Zero();
  const PuppetDeviceStop& s = limits.stops[limits.stop[joint]];
  const Eigen::Quaterniond device = (s.pre.conjugate() * r * s.post.conjugate()).normalized();
  const Eigen::Quaterniond reachable = reachable_joint_rotation(device, s.type);
  return s.post.conjugate() * rotation_log(reachable.conjugate() * device);
}

double puppet_limit_violation(const PuppetJointLimits& limits, int joint, const Eigen::Quaterniond& r) {
  return std::max(puppet_limit_excess(limits, joint, r).lpNorm<Eigen::Infinity>(),
                  puppet_stop_excess(limits, joint, r).lpNorm<Eigen::Infinity>());
}

}  // namespace tangible
