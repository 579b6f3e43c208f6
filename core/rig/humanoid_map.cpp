#include "core/rig/humanoid_map.h"

#include <array>

namespace tangible {
namespace {

// VRM 1.0's names, in HumanBone order.
constexpr std::array<std::string_view, kHumanBoneCount> kHumanBoneNames = {
    "hips",
    "spine",
    "chest",
    "upperChest",
    "neck",
    "head",
    "leftEye",
    "rightEye",
    "jaw",
    "leftUpperLeg",
    "leftLowerLeg",
    "leftFoot",
    "leftToes",
    "rightUpperLeg",
    "rightLowerLeg",
    "rightFoot",
    "rightToes",
    "leftShoulder",
    "leftUpperArm",
    "leftLowerArm",
    "leftHand",
    "rightShoulder",
    "rightUpperArm",
    "rightLowerArm",
    "rightHand",
    "leftThumbMetacarpal",
    "leftThumbProximal",
    "leftThumbDistal",
    "leftIndexProximal",
    "leftIndexIntermediate",
    "leftIndexDistal",
    "leftMiddleProximal",
    "leftMiddleIntermediate",
    "leftMiddleDistal",
    "leftRingProximal",
    "leftRingIntermediate",
    "leftRingDistal",
    "leftLittleProximal",
    "leftLittleIntermediate",
    "leftLittleDistal",
    "rightThumbMetacarpal",
    "rightThumbProximal",
    "rightThumbDistal",
    "rightIndexProximal",
    "rightIndexIntermediate",
    "rightIndexDistal",
    "rightMiddleProximal",
    "rightMiddleIntermediate",
    "rightMiddleDistal",
    "rightRingProximal",
    "rightRingIntermediate",
    "rightRingDistal",
    "rightLittleProximal",
    "rightLittleIntermediate",
    "rightLittleDistal",
};

}  // namespace

std::string_view human_bone_name(HumanBone bone) {
  const int i = static_cast<int>(bone);
  return i >= 0 && i < kHumanBoneCount ? kHumanBoneNames[i] : std::string_view{};
}

int human_bone_from_name(std::string_view vrm1_name) {
  for (int i = 0; i < kHumanBoneCount; ++i)
    if (kHumanBoneNames[i] == vrm1_name) return i;
  return -1;
}

bool human_bone_required(HumanBone bone) {
  switch (bone) {
    case HumanBone::kHips:
    case HumanBone::kSpine:
    case HumanBone::kHead:
    case HumanBone::kLeftUpperLeg:
    case HumanBone::kLeftLowerLeg:
    case HumanBone::kLeftFoot:
    case HumanBone::kRightUpperLeg:
    case HumanBone::kRightLowerLeg:
    case HumanBone::kRightFoot:
    case HumanBone::kLeftUpperArm:
    case HumanBone::kLeftLowerArm:
    case HumanBone::kLeftHand:
    case HumanBone::kRightUpperArm:
    case HumanBone::kRightLowerArm:
    case HumanBone::kRightHand:
      return true;
    default:
      return false;
  }
}

std::string_view humanoid_source_name(HumanoidSource source) {
  switch (source) {
    case HumanoidSource::kVrm0:
      return "vrm0";
    case HumanoidSource::kVrm1:
      return "vrm1";
    case HumanoidSource::kNames:
      return "names";
    case HumanoidSource::kTopology:
      return "topology";
    case HumanoidSource::kNone:
      break;
  }
  return "none";
}

}  // namespace tangible
