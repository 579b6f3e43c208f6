// read_vrm_humanoid: the humanoid bone map of a VRM avatar, from the glTF JSON's root extensions:
//   VRM 1.0  extensions.VRMC_vrm.humanoid.humanBones   a MAP  {"hips": {"node": 3}, ...}
//   VRM 0.x  extensions.VRM.humanoid.humanBones        a LIST [{"bone": "hips", "node": 3}, ...]
// (vrm-c/vrm-specification, specification/VRMC_vrm-1.0 and specification/0.0). VRM 0.x avatars face -Z,
// VRM 1.0 avatars +Z (the map's source tells which). VRM 0.x's thumb bones "thumbProximal / Intermediate /
// Distal" are VRM 1.0's "thumbMetacarpal / Proximal / Distal" and are stored under the 1.0 names.
// Also VRM's names of the human bones, in HumanBone order (io/'s own table: the file format's names).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/common/result.h"
#include "core/rig/humanoid_map.h"
#include "core/rig/skeleton.h"

namespace tangible::io {

// VRM 1.0's name of `bone` ("hips", "leftThumbMetacarpal", ...).
std::string_view vrm1_bone_name(HumanBone bone);
// VRM 0.x's name of `bone` ("leftThumbProximal" for kLeftThumbMetacarpal; the others as in 1.0).
std::string_view vrm0_bone_name(HumanBone bone);
// The bone named `name` in VRM 1.0 (vrm0 = false) or VRM 0.x (vrm0 = true) naming; -1 when unknown.
int vrm_bone_from_name(std::string_view name, bool vrm0);

// Which VRM extension a glTF JSON carries: 1 (VRMC_vrm), 0 (VRM), -1 (neither). 1.0 wins when both are.
int vrm_version(const nlohmann::json& gltf);

struct VrmHumanoidRead {
  HumanoidMap map;                  // source kVrm1 / kVrm0, or kNone when the file has no VRM extension
  std::vector<std::string> notes;   // what was skipped, one user-facing line each (unknown bone names,
                                    // bones on nodes that are not joints of the skeleton)
};

// Inputs:  gltf      the file's JSON (io/gltf_document's GltfDocument::json)
//          skeleton  the imported skeleton (gltf_nodes: the glTF node of each joint)
//          filename  for messages
// Output:  the map (joint indices into `skeleton`). A file without a VRM extension gives source kNone and
//          no error. Errors (malformed extension: wrong JSON types, a node index outside the file's nodes,
//          one node claimed by two bones, one bone given twice, a required bone missing) read
//          "<file>: extensions.VRMC_vrm.humanoid.humanBones.leftHand: node 99 is not a node of the file".
Result<VrmHumanoidRead> read_vrm_humanoid(const nlohmann::json& gltf, const Skeleton& skeleton,
                                          const std::string& filename);

}  // namespace tangible::io
