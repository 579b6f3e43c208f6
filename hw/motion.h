// Motion: the joint angles of a simulated device over time, as keyframes (one JointAngles per device
// part; splitters stay zero) interpolated smoothly and looped. Three sources: the plan's sample poses,
// random poses within joint limits, or a text file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/device/joint_angles.h"
#include "core/device/plan.h"
#include "core/common/result.h"
#include "hw/device_description.h"

namespace tangible::hw {

class Motion {
 public:
  // All parts at zero angles, forever.
  static Motion still(const DeviceDescription& device);
  // Through the plan's sample poses (PlanSample::device_rotations), `seconds_per_sample` each, looped.
  // A plan without samples holds each joint's rest rotation.
  static Result<Motion> from_samples(const Plan& plan, const DeviceDescription& device,
                                     double seconds_per_sample = 2.0);
  // Random poses every `seconds_per_pose`: bends uniform in +-bend_limit, twists in +-pi (radians).
  static Motion random(const DeviceDescription& device, uint64_t seed, double seconds_per_pose = 1.5,
                       double bend_limit = 1.3, double duration = 600.0);
  // Text file: lines "time a1 a2 ... " with 4 angles in degrees (twist1 bend_a bend_b twist2) per joint
  // part in device order; '#' starts a comment; times increase. Errors name the file and line.
  static Result<Motion> from_file(const std::string& path, const DeviceDescription& device);

  // Angles of every device part at time t (seconds; looped over duration()). out.size() = #parts.
  void evaluate(double t, std::vector<JointAngles>& out) const;
  double duration() const { return times_.empty() ? 0.0 : times_.back(); }
  // Largest angular speed between keys, radians per second (bounds how far angles move in a given time).
  double max_speed() const;

 private:
  std::vector<double> times_;                   // increasing, times_[0] = 0
  std::vector<std::vector<JointAngles>> keys_;  // [key][part]
};

}  // namespace tangible::hw
