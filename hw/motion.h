// Motion: the joint angles of a simulated device over time, as keyframes (one JointAngles per device
// part; splitters stay zero) interpolated smoothly and looped. Three sources: the plan's sample poses,
// random poses within joint limits, or keyframes (io/motion_file reads them from a text file).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/device/joint_angles.h"
#include "core/device/plan.h"
#include "core/common/result.h"
#include "core/live/joint_angle_keys.h"
#include "hw/device_description.h"

namespace tangible::hw {

class Motion {
 public:
  // All parts at zero angles, forever.
  static Motion still(const DeviceDescription& device);
  // Through the plan's sample poses (PlanSample::device_rotations), `seconds_per_sample` each, looped.
  // A plan without samples holds each joint's rest rotation. A kit joint with fewer angles or end stops
  // (plan.kit.joint, e.g. the DIY joint: no twist 2) takes the nearest angles it can
  // (reachable_joint_angles, core/device/joint_limits.h), free joints included. Free joints (no plan part) cycle through
  // neutral, bend a +45, bend a -45, twist +45 and bend b +45 degrees, one per sample (the four expressions
  // of the default blend-shape mapping, core/device/morph_mapping.h).
  static Result<Motion> from_samples(const Plan& plan, const DeviceDescription& device,
                                     double seconds_per_sample = 2.0);
  // Random poses every `seconds_per_pose`: bends uniform in +-bend_limit, twists in +-pi (radians).
  static Motion random(const DeviceDescription& device, uint64_t seed, double seconds_per_pose = 1.5,
                       double bend_limit = 1.3, double duration = 600.0);
  // Keyframes of the joint parts in device order (io/motion_file). Errors: sizes that disagree with the
  // device, times that do not increase.
  static Result<Motion> from_keys(const DeviceDescription& device, const JointAngleKeys& keys);

  // Angles of every device part at time t (seconds; looped over duration()). out.size() = #parts.
  void evaluate(double t, std::vector<JointAngles>& out) const;
  double duration() const { return times_.empty() ? 0.0 : times_.back(); }

 private:
  std::vector<double> times_;                   // increasing, times_[0] = 0
  std::vector<std::vector<JointAngles>> keys_;  // [key][part]
};

}  // namespace tangible::hw
