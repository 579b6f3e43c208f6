// humanoid_retarget: poses of one humanoid played on another of different proportions and rest pose,
// through both characters' humanoid maps (e.g. `--poses other.glb`).
#pragma once

#include <vector>

#include "core/rig/humanoid_map.h"
#include "core/rig/pose.h"
#include "core/rig/skeleton.h"

namespace tangible {

// Inputs:  source, source_map    the skeleton the poses are for and its humanoid map
//          source_poses          #P poses of `source` (#J_source local transforms each)
//          target, target_map    the character to pose and its humanoid map
// Output:  #P poses of `target` (clip and time copied): each mapped bone takes the source bone's world
//          direction and twist relative to the source's rest, applied to the target's rest; the hips'
//          height scales with the legs' length so that feet keep the target's ground; unmapped target
//          bones stay at their default transform.
std::vector<SamplePose> retarget_humanoid_poses(const Skeleton& source, const HumanoidMap& source_map,
                                                const std::vector<SamplePose>& source_poses,
                                                const Skeleton& target, const HumanoidMap& target_map);

}  // namespace tangible
