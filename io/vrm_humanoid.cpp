#include "io/vrm_humanoid.h"

#include <array>

namespace tangible::io {

namespace {

using nlohmann::json;

// VRM 1.0 names in HumanBone order (specification/VRMC_vrm-1.0/humanoid.md).
constexpr std::array<std::string_view, kHumanBoneCount> kVrm1BoneNames = {
    "hips", "spine", "chest", "upperChest", "neck", "head", "leftEye", "rightEye", "jaw",
    "leftUpperLeg", "leftLowerLeg", "leftFoot", "leftToes",
    "rightUpperLeg", "rightLowerLeg", "rightFoot", "rightToes",
    "leftShoulder", "leftUpperArm", "leftLowerArm", "leftHand",
    "rightShoulder", "rightUpperArm", "rightLowerArm", "rightHand",
    "leftThumbMetacarpal", "leftThumbProximal", "leftThumbDistal",
    "leftIndexProximal", "leftIndexIntermediate", "leftIndexDistal",
    "leftMiddleProximal", "leftMiddleIntermediate", "leftMiddleDistal",
    "leftRingProximal", "leftRingIntermediate", "leftRingDistal",
    "leftLittleProximal", "leftLittleIntermediate", "leftLittleDistal",
    "rightThumbMetacarpal", "rightThumbProximal", "rightThumbDistal",
    "rightIndexProximal", "rightIndexIntermediate", "rightIndexDistal",
    "rightMiddleProximal", "rightMiddleIntermediate", "rightMiddleDistal",
    "rightRingProximal", "rightRingIntermediate", "rightRingDistal",
    "rightLittleProximal", "rightLittleIntermediate", "rightLittleDistal"};

// VRM 0.x renames the three thumb bones (specification/0.0/schema/vrm.humanoid.bone.schema.json).
std::string_view vrm0_thumb_name(HumanBone bone) {
  switch (bone) {
    case HumanBone::kLeftThumbMetacarpal: return "leftThumbProximal";
    case HumanBone::kLeftThumbProximal: return "leftThumbIntermediate";
    case HumanBone::kRightThumbMetacarpal: return "rightThumbProximal";
    case HumanBone::kRightThumbProximal: return "rightThumbIntermediate";
    default: return {};
  }
}

constexpr std::array<HumanBone, 15> kRequiredBones = {
    HumanBone::kHips, HumanBone::kSpine, HumanBone::kHead,
    HumanBone::kLeftUpperLeg, HumanBone::kLeftLowerLeg, HumanBone::kLeftFoot,
    HumanBone::kRightUpperLeg, HumanBone::kRightLowerLeg, HumanBone::kRightFoot,
    HumanBone::kLeftUpperArm, HumanBone::kLeftLowerArm, HumanBone::kLeftHand,
    HumanBone::kRightUpperArm, HumanBone::kRightLowerArm, HumanBone::kRightHand};

}  // namespace

std::string_view vrm1_bone_name(HumanBone bone) {
  const int b = static_cast<int>(bone);
  return b >= 0 && b < kHumanBoneCount ? kVrm1BoneNames[b] : std::string_view{};
}

std::string_view vrm0_bone_name(HumanBone bone) {
  const std::string_view thumb = vrm0_thumb_name(bone);
  return thumb.empty() ? vrm1_bone_name(bone) : thumb;
}

int vrm_bone_from_name(std::string_view name, bool vrm0) {
  for (int b = 0; b < kHumanBoneCount; ++b)
    if ((vrm0 ? vrm0_bone_name(static_cast<HumanBone>(b)) : kVrm1BoneNames[b]) == name) return b;
  return -1;
}

int vrm_version(const json& gltf) {
  if (!gltf.is_object() || !gltf.contains("extensions") || !gltf["extensions"].is_object()) return -1;
  const json& ext = gltf["extensions"];
  if (ext.contains("VRMC_vrm")) return 1;
  if (ext.contains("VRM")) return 0;
  return -1;
}

Result<VrmHumanoidRead> read_vrm_humanoid(const json& gltf, const Skeleton& skeleton, const std::string& filename) {
  VrmHumanoidRead out;
  const int version = vrm_version(gltf);
  if (version < 0) return out;
  const bool vrm0 = version == 0;
  const std::string ext_name = vrm0 ? "VRM" : "VRMC_vrm";
  const std::string where = filename + ": extensions." + ext_name;
  const json& ext = gltf["extensions"][ext_name];
  if (!ext.is_object()) return Error{where + ": is not an object"};
  if (!ext.contains("humanoid")) return Error{where + ": has no humanoid"};
  const json& humanoid = ext["humanoid"];
  if (!humanoid.is_object() || !humanoid.contains("humanBones"))
    return Error{where + ".humanoid: has no humanBones"};
  const json& bones = humanoid["humanBones"];
  if (vrm0 ? !bones.is_array() : !bones.is_object())
    return Error{where + ".humanoid.humanBones: is not " + (vrm0 ? "a list" : "an object")};

  const size_t node_count = gltf.contains("nodes") && gltf["nodes"].is_array() ? gltf["nodes"].size() : 0;
  std::vector<int> node_joint(node_count, -1);
  for (int j = 0; j < skeleton.joint_count(); ++j)
    if (skeleton.gltf_nodes[j] >= 0 && static_cast<size_t>(skeleton.gltf_nodes[j]) < node_count)
      node_joint[skeleton.gltf_nodes[j]] = j;
  std::vector<int> node_bone(node_count, -1);

  // One entry: bone name, its JSON object (holding "node"), and where it is for messages.
  auto take = [&](const std::string& name, const json& entry, const std::string& at) -> Status {
    if (!entry.is_object() || !entry.contains("node") || !entry["node"].is_number_integer())
      return Error{at + ": has no integer node"};
    const long long node = entry["node"].get<long long>();
    if (node < 0 || static_cast<size_t>(node) >= node_count)
      return Error{at + ": node " + std::to_string(node) + " is not a node of the file (" +
                   std::to_string(node_count) + " nodes)"};
    const int bone = vrm_bone_from_name(name, vrm0);
    if (bone < 0) {
      out.notes.push_back(where + ": unknown human bone '" + name + "' ignored");
      return {};
    }
    if (out.map.joints[bone] >= 0 || (vrm0 && node_bone[node] == bone))
      return Error{at + ": bone " + name + " is given twice"};
    if (node_bone[node] >= 0)
      return Error{at + ": node " + std::to_string(node) + " is already bone " +
                   std::string(kVrm1BoneNames[node_bone[node]])};
    node_bone[node] = bone;
    const int joint = node_joint[node];
    if (joint < 0) {
      out.notes.push_back(where + ": bone " + name + " (node " + std::to_string(node) +
                          ") is not a joint of the skin; left out of the humanoid map");
      return {};
    }
    out.map.joints[bone] = joint;
    return {};
  };

  if (vrm0) {
    for (size_t i = 0; i < bones.size(); ++i) {
      const std::string at = where + ".humanoid.humanBones[" + std::to_string(i) + "]";
      const json& entry = bones[i];
      if (!entry.is_object() || !entry.contains("bone") || !entry["bone"].is_string())
        return Error{at + ": has no bone name"};
      if (Status st = take(entry["bone"].get<std::string>(), entry, at); !st) return Error{st.error()};
    }
  } else {
    for (auto it = bones.begin(); it != bones.end(); ++it)
      if (Status st = take(it.key(), it.value(), where + ".humanoid.humanBones." + it.key()); !st)
        return Error{st.error()};
  }
  std::string missing;
  for (HumanBone b : kRequiredBones)
    if (out.map.joint(b) < 0) missing += (missing.empty() ? "" : ", ") + std::string(vrm1_bone_name(b));
  if (!missing.empty())
    return Error{where + ".humanoid: required bone(s) missing or not joints: " + missing};
  out.map.source = vrm0 ? HumanoidSource::kVrm0 : HumanoidSource::kVrm1;
  return out;
}

}  // namespace tangible::io
