#include "core/device/retarget.h"

#include <cassert>
#include <cmath>
#include <string>

#include "core/rig/transform.h"

namespace tangible {

Result<Retarget> make_retarget(const Plan& plan, const Skeleton& skeleton) {
  Retarget r;
  r.part_count = static_cast<int>(plan.parts.size());
  r.joint_count = skeleton.joint_count();
  std::vector<int> driver(skeleton.joint_count(), -1);
  for (int i = 0; i < r.part_count; ++i) {
    const PlanPart& part = plan.parts[i];
    const std::string where = "plan: parts/" + std::to_string(i) + " (" + part.label + ")";
    if (part.parent >= i)
      return Error{where + ": parent " + std::to_string(part.parent) + " is not an earlier part"};
    if (part.kind != PartKind::kJoint) continue;
    if (part.joint < 0 || part.joint >= skeleton.joint_count())
      return Error{where + ": drives joint " + std::to_string(part.joint) + " but the skeleton has " +
                   std::to_string(skeleton.joint_count()) + " joints"};
    if (driver[part.joint] >= 0)
      return Error{where + ": joint " + skeleton.names[part.joint] + " is already driven by parts/" +
                   std::to_string(driver[part.joint])};
    if (!usable_rotation(part.pre) || !usable_rotation(part.post))
      return Error{where + ": pre/post rotation is not a rotation"};
    driver[part.joint] = i;
    r.parts.push_back(i);
    r.bones.push_back(part.joint);
    r.pre.push_back(part.pre.normalized());
    r.post.push_back(part.post.normalized());
  }
  return r;
}

void retarget_driven(const Retarget& r, std::span<const Eigen::Quaterniond> device_rotations,
                     std::span<Eigen::Quaterniond> driven) {
  assert(static_cast<int>(device_rotations.size()) == r.part_count);
  assert(driven.size() == r.bones.size());
  for (size_t k = 0; k < r.bones.size(); ++k) driven[k] = r.pre[k] * device_rotations[r.parts[k]] * r.post[k];
}

void retarget(const Retarget& r, std::span<const Eigen::Quaterniond> device_rotations,
              std::span<Eigen::Quaterniond> local_rotations) {
  assert(static_cast<int>(device_rotations.size()) == r.part_count);
  assert(static_cast<int>(local_rotations.size()) == r.joint_count);
  for (size_t k = 0; k < r.bones.size(); ++k)
    local_rotations[r.bones[k]] = r.pre[k] * device_rotations[r.parts[k]] * r.post[k];
}

Pose retarget_pose(const Retarget& r, const Skeleton& skeleton,
                   std::span<const Eigen::Quaterniond> device_rotations) {
  Pose pose{skeleton.bind_local};
  for (size_t k = 0; k < r.bones.size(); ++k)
    pose.local[r.bones[k]].rotation = r.pre[k] * device_rotations[r.parts[k]] * r.post[k];
  return pose;
}

Status check_device_rotations(const Retarget& r, std::span<const Eigen::Quaterniond> device_rotations,
                              const std::string& what) {
  if (static_cast<int>(device_rotations.size()) != r.part_count)
    return Error{what + ": " + std::to_string(device_rotations.size()) + " device rotations for a plan of " +
                 std::to_string(r.part_count) + " parts"};
  for (int p : r.parts)
    if (!usable_rotation(device_rotations[p]))
      return Error{what + ": rotation of part " + std::to_string(p) + " is not a rotation"};
  return {};
}

}  // namespace tangible
