#include "core/humanoid/humanoid_retarget.h"

#include "core/humanoid/humanoid_body.h"

namespace tangible {

std::vector<SamplePose> retarget_humanoid_poses(const Skeleton& source, const HumanoidMap& source_map,
                                                const std::vector<SamplePose>& source_poses,
                                                const Skeleton& target, const HumanoidMap& target_map) {
  std::vector<SamplePose> out;
  if (!source_map.is_humanoid() || !target_map.is_humanoid()) return out;
  const HumanoidRest from = humanoid_rest(source, source_map);
  const HumanoidRest to = humanoid_rest(target, target_map);
  out.reserve(source_poses.size());
  for (const SamplePose& sp : source_poses) {
    if (static_cast<int>(sp.pose.local.size()) != source.joint_count()) continue;
    BodyPose bp = body_pose_of(source, source_map, from, sp.pose);
    // A bone the target has and the source lacks inherits its nearest given ancestor (apply_body_pose).
    SamplePose o;
    o.clip = sp.clip;
    o.time = sp.time;
    // hips_offset is in leg lengths: the hips' displacement scales with the legs.
    o.pose = apply_body_pose(target, target_map, to, bp);
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace tangible
