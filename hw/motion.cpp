#include "hw/motion.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <numbers>

#include "core/device/joint_limits.h"

namespace tangible::hw {

namespace {
double& at(JointAngles& a, int i) {
  return i == 0 ? a.twist1 : i == 1 ? a.bend_a : i == 2 ? a.bend_b : a.twist2;
}
double at(const JointAngles& a, int i) {
  return i == 0 ? a.twist1 : i == 1 ? a.bend_a : i == 2 ? a.bend_b : a.twist2;
}

// Closes the loop: the last key equals the first, `gap` seconds after the previous one.
void close_loop(std::vector<double>& times, std::vector<std::vector<JointAngles>>& keys, double gap) {
  if (keys.empty()) return;
  keys.push_back(keys.front());
  times.push_back((times.empty() ? 0.0 : times.back()) + gap);
}
}  // namespace

Motion Motion::still(const DeviceDescription& device) {
  Motion m;
  m.times_ = {0.0, 1.0};
  m.keys_.assign(2, std::vector<JointAngles>(device.parts.size()));
  return m;
}

Result<Motion> Motion::from_samples(const Plan& plan, const DeviceDescription& device,
                                    double seconds_per_sample) {
  if (seconds_per_sample <= 0) return Error{"motion: seconds per sample must be > 0"};
  Motion m;
  std::vector<JointAngles> previous(device.parts.size());
  // A kit joint with fewer angles or with end stops (the DIY joint: twist on ring 1 only, stops) takes only
  // its own angles: the nearest reachable ones, as the reduction fitted them (core/device/joint_limits.h).
  const JointType& type = plan.kit.joint;
  const bool restricted = !type.unrestricted();
  auto pose = [&](auto rotation_of) {
    std::vector<JointAngles> key(device.parts.size());
    for (size_t i = 0; i < device.parts.size(); ++i) {
      if (device.parts[i].kind != PartKind::kJoint) continue;
      if (device.parts[i].plan_index < 0) {  // a free joint
        constexpr double q = std::numbers::pi / 4;
        static const JointAngles kCycle[5] = {{}, {0, q, 0, 0}, {0, -q, 0, 0}, {q / 2, 0, 0, q / 2}, {0, 0, q, 0}};
        const JointAngles& c = kCycle[m.keys_.size() % 5];
        key[i] = restricted ? reachable_joint_angles(joint_rotation(c), type) : c;
        continue;
      }
      const Eigen::Quaterniond r = rotation_of(device.parts[i].plan_index);
      key[i] = restricted ? reachable_joint_angles(r, type)
                          : joint_angles_from_rotation(r, m.keys_.empty() ? nullptr : &previous[i]);
    }
    previous = key;
    m.times_.push_back(m.keys_.empty() ? 0.0 : m.times_.back() + seconds_per_sample);
    m.keys_.push_back(std::move(key));
  };
  for (size_t s = 0; s < plan.samples.size(); ++s)
    if (plan.samples[s].device_rotations.size() != plan.parts.size())
      return Error{"plan: samples/" + std::to_string(s) + ": " +
                   std::to_string(plan.samples[s].device_rotations.size()) + " device rotations for " +
                   std::to_string(plan.parts.size()) + " parts"};
  // With free joints, at least one pass of their cycle (the plan's samples repeated as needed).
  const bool free = std::any_of(device.parts.begin(), device.parts.end(),
                                [](const DevicePart& p) { return p.kind == PartKind::kJoint && p.plan_index < 0; });
  const size_t n = std::max<size_t>(plan.samples.size(), 1);
  const size_t keys = free ? std::max<size_t>(n, 5) : n;
  for (size_t k = 0; k < keys; ++k) {
    if (plan.samples.empty())
      pose([&](int pi) { return plan.parts[pi].rest_rotation; });
    else
      pose([&](int pi) { return plan.samples[k % n].device_rotations[pi]; });
  }
  close_loop(m.times_, m.keys_, seconds_per_sample);
  return m;
}

Motion Motion::random(const DeviceDescription& device, uint64_t seed, double seconds_per_pose,
                      double bend_limit, double duration) {
  Motion m;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> bend(-bend_limit, bend_limit), twist(-std::numbers::pi, std::numbers::pi);
  const int n = std::max(2, static_cast<int>(duration / seconds_per_pose));
  for (int k = 0; k < n; ++k) {
    std::vector<JointAngles> key(device.parts.size());
    for (size_t i = 0; i < device.parts.size(); ++i)
      if (device.parts[i].kind == PartKind::kJoint) key[i] = {twist(rng), bend(rng), bend(rng), twist(rng)};
    m.times_.push_back(k * seconds_per_pose);
    m.keys_.push_back(std::move(key));
  }
  close_loop(m.times_, m.keys_, seconds_per_pose);
  return m;
}

Result<Motion> Motion::from_keys(const DeviceDescription& device, const JointAngleKeys& keys) {
  const int joints = device.joint_count();
  if (keys.poses.empty() || keys.times.size() != keys.poses.size())
    return Error{"motion: " + std::to_string(keys.times.size()) + " times for " +
                 std::to_string(keys.poses.size()) + " poses"};
  Motion m;
  for (size_t k = 0; k < keys.poses.size(); ++k) {
    if (static_cast<int>(keys.poses[k].size()) != joints)
      return Error{"motion: key " + std::to_string(k) + ": " + std::to_string(keys.poses[k].size()) +
                   " joints, the device has " + std::to_string(joints)};
    if (k > 0 && keys.times[k] <= keys.times[k - 1])
      return Error{"motion: key " + std::to_string(k) + ": time does not increase"};
    std::vector<JointAngles> key(device.parts.size());
    int j = 0;
    for (size_t i = 0; i < device.parts.size(); ++i)
      if (device.parts[i].kind == PartKind::kJoint) key[i] = keys.poses[k][j++];
    m.times_.push_back(keys.times[k] - keys.times.front());
    m.keys_.push_back(std::move(key));
  }
  if (m.keys_.size() == 1) close_loop(m.times_, m.keys_, 1.0);
  return m;
}

void Motion::evaluate(double t, std::vector<JointAngles>& out) const {
  out.assign(keys_.front().size(), JointAngles{});
  const double d = duration();
  if (d <= 0) {
    out = keys_.front();
    return;
  }
  t = std::fmod(t, d);
  if (t < 0) t += d;
  const size_t k =
      std::min<size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin(), times_.size() - 1);
  const size_t k0 = k - 1;
  const double u = (t - times_[k0]) / (times_[k] - times_[k0]);
  const double s = u * u * (3 - 2 * u);  // smoothstep: zero speed at the keys
  for (size_t i = 0; i < out.size(); ++i)
    for (int a = 0; a < 4; ++a)
      at(out[i], a) = at(keys_[k0][i], a) + s * (at(keys_[k][i], a) - at(keys_[k0][i], a));
}

}  // namespace tangible::hw
