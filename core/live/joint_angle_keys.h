// JointAngleKeys: keyframed model angles of a device's joint parts (a recorded or scripted motion), as
// plain data: io/motion_file reads them, hw::Motion plays them on the simulated device.
#pragma once

#include <vector>

#include "core/device/joint_angles.h"

namespace tangible {

struct JointAngleKeys {
  std::vector<double> times;                    // seconds, increasing, times[0] = 0
  std::vector<std::vector<JointAngles>> poses;  // [key][joint part], joint parts in device order
};

}  // namespace tangible
