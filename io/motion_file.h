// motion_file: the simulator's motion text format. One pose a line, "time a1 a2 ...": the time in seconds
// (increasing; the first key is moved to 0), then 4 angles in degrees (twist1 bend_a bend_b twist2) per joint
// part in device order; commas count as spaces, '#' starts a comment. A single pose is held for one second.
#pragma once

#include <string>

#include "core/common/result.h"
#include "core/live/joint_angle_keys.h"

namespace tangible::io {

// Inputs: joint_parts = the device's number of joint parts. Errors name the file and line.
Result<JointAngleKeys> read_motion_file(const std::string& path, int joint_parts);

}  // namespace tangible::io
