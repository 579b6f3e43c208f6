// HumanoidMap: which joint of a skeleton plays which human bone, with VRM's bone names. Plain data, made by
// io/ (from a VRM file's humanoid extension) or by core/humanoid/humanoid_recognition (from bone names,
// checked by topology); read by the pose library, retargeting, `tangible info` and the VRM Animation export.
#pragma once

#include <array>
#include <string_view>

namespace tangible {

// The human bones of VRM 1.0 (vrm-c/vrm-specification, VRMC_vrm humanoid), in the spec's order. VRM 0.x
// uses the same names except that 1.0's "leftThumbMetacarpal/Proximal/Distal" are 0.x's
// "leftThumbProximal/Intermediate/Distal" (io/ maps them on read and write).
enum class HumanBone : int {
  kHips, kSpine, kChest, kUpperChest, kNeck, kHead, kLeftEye, kRightEye, kJaw,
  kLeftUpperLeg, kLeftLowerLeg, kLeftFoot, kLeftToes,
  kRightUpperLeg, kRightLowerLeg, kRightFoot, kRightToes,
  kLeftShoulder, kLeftUpperArm, kLeftLowerArm, kLeftHand,
  kRightShoulder, kRightUpperArm, kRightLowerArm, kRightHand,
  kLeftThumbMetacarpal, kLeftThumbProximal, kLeftThumbDistal,
  kLeftIndexProximal, kLeftIndexIntermediate, kLeftIndexDistal,
  kLeftMiddleProximal, kLeftMiddleIntermediate, kLeftMiddleDistal,
  kLeftRingProximal, kLeftRingIntermediate, kLeftRingDistal,
  kLeftLittleProximal, kLeftLittleIntermediate, kLeftLittleDistal,
  kRightThumbMetacarpal, kRightThumbProximal, kRightThumbDistal,
  kRightIndexProximal, kRightIndexIntermediate, kRightIndexDistal,
  kRightMiddleProximal, kRightMiddleIntermediate, kRightMiddleDistal,
  kRightRingProximal, kRightRingIntermediate, kRightRingDistal,
  kRightLittleProximal, kRightLittleIntermediate, kRightLittleDistal,
  kCount
};
inline constexpr int kHumanBoneCount = static_cast<int>(HumanBone::kCount);

// VRM 1.0's name of a bone ("hips", "leftUpperLeg", ...), and the reverse (-1 when unknown).
std::string_view human_bone_name(HumanBone bone);
int human_bone_from_name(std::string_view vrm1_name);
// The 15 bones VRM requires: hips, spine, head, and both sides' upper leg, lower leg, foot, upper arm,
// lower arm, hand.
bool human_bone_required(HumanBone bone);

// kNames: recognised from bone names, checked by topology; kTopology: a skeleton without usable names
// (e.g. every joint unnamed) recognised from its tree and bind geometry alone (humanoid_recognition.h).
enum class HumanoidSource { kNone, kVrm0, kVrm1, kNames, kTopology };
// "none", "vrm0", "vrm1", "names", "topology"
std::string_view humanoid_source_name(HumanoidSource source);

struct HumanoidMap {
  HumanoidSource source = HumanoidSource::kNone;
  // Joint index (into the Skeleton) of each human bone, -1 when the character has no such bone. All -1 when
  // source == kNone.
  std::array<int, kHumanBoneCount> joints = filled(-1);

  bool is_humanoid() const { return source != HumanoidSource::kNone; }
  int joint(HumanBone bone) const { return joints[static_cast<int>(bone)]; }
  int& joint(HumanBone bone) { return joints[static_cast<int>(bone)]; }

 private:
  static constexpr std::array<int, kHumanBoneCount> filled(int v) {
    std::array<int, kHumanBoneCount> a{};
    for (int& x : a) x = v;
    return a;
  }
};

}  // namespace tangible
