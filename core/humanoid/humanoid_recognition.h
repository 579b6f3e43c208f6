// humanoid_recognition: which joint of a skeleton is which human bone, from the bone names (the common
// conventions: Mixamo "mixamorig:LeftUpLeg", VRoid/Unity "J_Bip_L_UpperArm", Unreal "pelvis"/"spine_01"/
// "thigh_l", Blender "upper_arm.L"/"DEF-thigh.R", "UpperArm.L", "Bip01 L Thigh", ...) or, for a skeleton
// without usable names, from its tree alone; either way checked by topology and bind geometry.
//
// The check (check_humanoid) is what keeps quadrupeds, fish, spiders and dragons out: hips that are the
// ancestor of two legs and of the head; two arms on the upper body, not on a leg; a head above the hips
// (hips -> head within ~45 degrees of +Y, glTF's up) and upper arms above the upper legs; feet below the
// hips; hands well above the feet (front legs of a quadruped reach the ground); plausible chain lengths (legs
// and arms 0.2x..4x the hips -> head distance, non-degenerate segments); left and right limbs on the same
// side; no wings and no extra limb longer than a leg on the torso (a tail, a third pair of limbs).
#pragma once

#include <string>

#include "core/rig/humanoid_map.h"
#include "core/rig/skeleton.h"

namespace tangible {

// Input:  skeleton  #J joints; names and the bind pose (bind_local, root_parent_world) are read
// Output: a map with source kNames (named bones found and checked), kTopology (no usable names; the tree
//         and geometry alone gave a humanoid that passes the check) or kNone (all joints -1). Fingers, eyes
//         and jaw are not mapped (the library and retargeting leave them at rest). `why` (optional) gets
//         one line: what was found, or why it is not a humanoid ("no upper arm named on the right", "the
//         hips -> head direction is 78 degrees from up (a horizontal body)", ...).
HumanoidMap recognize_humanoid(const Skeleton& skeleton, std::string* why = nullptr);

// The topology and geometry check above, on any map (e.g. one read from a VRM file). true when it passes;
// otherwise `why` gets the reason.
bool check_humanoid(const Skeleton& skeleton, const HumanoidMap& map, std::string* why = nullptr);

// The required bones (human_bone_required) that `map` lacks, comma separated VRM names ("" when complete).
std::string missing_required_bones(const HumanoidMap& map);

}  // namespace tangible
