// retarget: device joint rotations -> local rotations of the bones they drive, through the plan's
// contract (core/device/plan.h):  q_bone = pre * R_joint * post.  Editable Plan data is converted once into a
// compact Retarget; the per-frame call is two quaternion products per joint and allocates nothing.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "core/device/plan.h"
#include "core/rig/pose.h"
#include "core/common/result.h"
#include "core/rig/skeleton.h"

namespace tangible {

struct Retarget {
  int part_count = 0;                         // #parts of the plan (size of a device rotation array)
  int joint_count = 0;                        // #J of the skeleton
  std::vector<int> parts;                     // #D indices into Plan::parts of the joint parts, in plan order
  std::vector<int> bones;                     // #D skeleton joint each of them drives (distinct)
  std::vector<Eigen::Quaterniond> pre, post;  // #D unit quaternions: q_bone = pre * R * post
};

// Errors: a joint part that drives no joint or one outside the skeleton, two parts driving the same
// bone, a non-finite or zero pre/post rotation, a parent index that is not earlier in the list.
Result<Retarget> make_retarget(const Plan& plan, const Skeleton& skeleton);

// Inputs:  device_rotations  #parts rotations R (PlanSample::device_rotations indexing; splitter entries
//                            are ignored), unit quaternions, each in its part's frame
// Output:  driven            #D local rotations of Retarget::bones (parent-joint frame)
void retarget_driven(const Retarget& retarget, std::span<const Eigen::Quaterniond> device_rotations,
                     std::span<Eigen::Quaterniond> driven);

// The same, written into a full #J array of local rotations: the driven bones are overwritten, every
// other entry is left as it is (callers start from the bind rotations, or let interpolation fill them).
void retarget(const Retarget& retarget, std::span<const Eigen::Quaterniond> device_rotations,
              std::span<Eigen::Quaterniond> local_rotations);

// Convenience for tools and tests: the bind pose with the driven bones' rotations from the device.
Pose retarget_pose(const Retarget& retarget, const Skeleton& skeleton,
                   std::span<const Eigen::Quaterniond> device_rotations);

// Checks a device rotation array against the plan (size, finite, non-zero) before it reaches the hot
// path, e.g. when read from a file or the wire. `what` names it in the message.
Status check_device_rotations(const Retarget& retarget, std::span<const Eigen::Quaterniond> device_rotations,
                              const std::string& what);

}  // namespace tangible
