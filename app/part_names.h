// part_names: how the window names a part of a plan, the same way everywhere (Reduce part list, instruction
// steps, Live tab): its label, a middle dot, then what it is on the character.
//   joint:    "J2 · wing_upper_L"   (the bone it drives)
//   splitter: "S1 · 5-way at hips"  (its kit type and the branching node it sits on)
//   phantom:  "P1 · phantom at hips"
// Without a skeleton (or with a joint index it does not hold), the bone is left out: "J2", "S1 · 5-way".
// Bones are named by bone_labels: a bone whose name means nothing ("node11") by its human bone or its place
// ("J3 · left upper leg", "J5 · left leg, 2nd from hips"; core/humanoid/readable_bone_names.h).
#pragma once

#include <string>
#include <vector>

#include "core/device/plan.h"
#include "core/rig/skeleton.h"

namespace tangible::app {

// The readable name of every bone of `skeleton` (#J, readable_bone_names), cached for the last skeleton
// asked about (the reference stays valid until another skeleton is asked about).
const std::vector<std::string>& bone_labels(const Skeleton& skeleton);

// `part` indexes plan.parts; out of range gives "part <n>".
std::string part_display_name(const Plan& plan, int part, const Skeleton* skeleton);

// The first joint part of the plan (the default for a part picker), or 0 when it has none.
int first_joint_part(const Plan& plan);

}  // namespace tangible::app
