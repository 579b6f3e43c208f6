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
// Output:  #P poses of `target` (clip and time copied; poses of the wrong size are skipped; empty when
//          either map is not a humanoid). Through the body frame of humanoid_body.h: each mapped bone
//          takes the source bone's world rotation relative to the source's canonical rest, applied to the
//          target's canonical rest (so T-pose and A-pose rests do not matter); a target bone the source
//          lacks keeps its nearest mapped ancestor's rotation; the hips' displacement is carried in leg
//          lengths, so the hips' height scales with the legs and the feet keep the target's ground;
//          unmapped target bones (fingers, helpers) stay at their default transform.
std::vector<SamplePose> retarget_humanoid_poses(const Skeleton& source, const HumanoidMap& source_map,
                                                const std::vector<SamplePose>& source_poses,
                                                const Skeleton& target, const HumanoidMap& target_map);

}  // namespace tangible
