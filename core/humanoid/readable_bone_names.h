// readable_bone_names: a name a novice can read for every bone, for skeletons whose own names mean nothing
// ("node11", "Bone.004", "" made "node11" by the importer): the human bone when the skeleton is a humanoid
// (humanoid_recognition.h: "left upper leg"), else the bone's place in the tree, from the topology and the
// bind positions alone ("left leg, 2nd from hips": the limb below the nearest branching bone, its side
// from the bind position across the body, its kind from the limb's direction, the count of bones from the
// branching one). Bones whose names mean something keep them.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/rig/skeleton.h"

namespace tangible {

// Whether a bone name says nothing about the bone: empty, digits only, or a generic word and a number
// ("node11", "joint_3", "Bone.004", "bone5", "mesh 2"), case-insensitive.
bool meaningless_bone_name(std::string_view name);

// Input:  skeleton  #J joints; names, parents and the bind pose are read
// Output: #J labels: names[j] where it means something, else the readable label described above. A
//         skeleton without a whole bind pose (bind_local, root_parent_world of #J) keeps its names.
std::vector<std::string> readable_bone_names(const Skeleton& skeleton);

}  // namespace tangible
