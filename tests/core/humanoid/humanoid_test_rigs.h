// Synthetic humanoid skeletons for the humanoid tests: one body (metres, +Y up, facing +Z) under several
// naming conventions, with a T-pose or A-pose rest and optionally odd bone frames.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/rig/skeleton.h"

namespace tangible::test {

enum class HumanoidNaming {
  kMixamo,
  kVroid,
  kUnreal,
  kBlender,
  kBlenderDef,
  kUpperCamelDot,
  kBiped,
  kUnnamed
};

// Roles in joint order (parents first): 0 hips, 1 spine, 2 chest, 3 neck, 4 head, then per side (left at 5,
// right at 14): shoulder, upper arm, lower arm, hand, index finger, upper leg, lower leg, foot, toes.
inline constexpr int kTestJointCount = 23;
inline constexpr int kTestHips = 0, kTestHead = 4;
inline int test_side_joint(bool left, int k) { return (left ? 5 : 14) + k; }  // k: 0 shoulder .. 8 toes

inline std::string test_joint_name(HumanoidNaming naming, int j) {
  static const char* center[][5] = {
      {"mixamorig:Hips", "mixamorig:Spine", "mixamorig:Spine1", "mixamorig:Neck", "mixamorig:Head"},
      {"J_Bip_C_Hips", "J_Bip_C_Spine", "J_Bip_C_Chest", "J_Bip_C_Neck", "J_Bip_C_Head"},
      {"pelvis", "spine_01", "spine_02", "neck_01", "head"},
      {"hips", "spine", "chest", "neck", "head"},
      {"DEF-hips", "DEF-spine", "DEF-chest", "DEF-neck", "DEF-head"},
      {"Hips", "Spine", "Chest", "Neck", "Head"},
      {"Bip01 Pelvis", "Bip01 Spine", "Bip01 Spine1", "Bip01 Neck", "Bip01 Head"},
  };
  // '#' is replaced by the side marker.
  static const char* sided[][9] = {
      {"mixamorig:#Shoulder", "mixamorig:#Arm", "mixamorig:#ForeArm", "mixamorig:#Hand",
       "mixamorig:#HandIndex1", "mixamorig:#UpLeg", "mixamorig:#Leg", "mixamorig:#Foot",
       "mixamorig:#ToeBase"},
      {"J_Bip_#_Shoulder", "J_Bip_#_UpperArm", "J_Bip_#_LowerArm", "J_Bip_#_Hand", "J_Bip_#_Index1",
       "J_Bip_#_UpperLeg", "J_Bip_#_LowerLeg", "J_Bip_#_Foot", "J_Bip_#_ToeBase"},
      {"clavicle_#", "upperarm_#", "lowerarm_#", "hand_#", "index_01_#", "thigh_#", "calf_#", "foot_#",
       "ball_#"},
      {"shoulder.#", "upper_arm.#", "forearm.#", "hand.#", "f_index.01.#", "thigh.#", "shin.#", "foot.#",
       "toe.#"},
      {"DEF-shoulder.#", "DEF-upper_arm.#", "DEF-forearm.#", "DEF-hand.#", "DEF-f_index.01.#", "DEF-thigh.#",
       "DEF-shin.#", "DEF-foot.#", "DEF-toe.#"},
      {"Shoulder.#", "UpperArm.#", "LowerArm.#", "Hand.#", "Index1.#", "UpperLeg.#", "LowerLeg.#", "Foot.#",
       "Toes.#"},
      {"Bip01 # Clavicle", "Bip01 # UpperArm", "Bip01 # Forearm", "Bip01 # Hand", "Bip01 # Finger0",
       "Bip01 # Thigh", "Bip01 # Calf", "Bip01 # Foot", "Bip01 # Toe0"},
  };
  static const char* markers[][2] = {{"Left", "Right"}, {"L", "R"}, {"l", "r"}, {"L", "R"},
                                     {"L", "R"},        {"L", "R"}, {"L", "R"}};
  if (naming == HumanoidNaming::kUnnamed) return "node" + std::to_string(j);
  const int n = static_cast<int>(naming);
  if (j < 5) return center[n][j];
  const bool left = j < 14;
  std::string s = sided[n][(j - 5) % 9];
  s.replace(s.find('#'), 1, markers[n][left ? 0 : 1]);
  return s;
}

struct TestHumanoidOptions {
  HumanoidNaming naming = HumanoidNaming::kMixamo;
  double arm_down_degrees = 0.0;  // 0: T-pose; 45: A-pose
  double leg_scale = 1.0;         // leg lengths
  bool odd_frames = false;        // every bone frame turned by an arbitrary rotation (same joint positions)
  Eigen::Matrix3d root = Eigen::Matrix3d::Identity();  // world rotation above the hips
};

inline Skeleton make_test_humanoid(const TestHumanoidOptions& o = {}) {
  using V = Eigen::Vector3d;
  std::vector<V> pos(kTestJointCount);
  std::vector<int> parent(kTestJointCount);
  pos[0] = V(0, 1.0, 0), parent[0] = -1;
  pos[1] = V(0, 1.1, 0), parent[1] = 0;
  pos[2] = V(0, 1.3, 0.01), parent[2] = 1;
  pos[3] = V(0, 1.5, 0), parent[3] = 2;
  pos[4] = V(0, 1.6, 0.01), parent[4] = 3;
  const double a = o.arm_down_degrees * 3.14159265358979323846 / 180.0;
  const double hip_y = 0.95, knee = 0.45 * o.leg_scale, shin = 0.42 * o.leg_scale;
  for (int s = 0; s < 2; ++s) {
    const bool left = s == 0;
    const double x = left ? 1.0 : -1.0;
    const int b = test_side_joint(left, 0);
    const V arm_dir(x * std::cos(a), -std::sin(a), 0);
    pos[b + 0] = V(x * 0.05, 1.45, 0), parent[b + 0] = 2;
    pos[b + 1] = V(x * 0.18, 1.45, 0), parent[b + 1] = b;
    pos[b + 2] = pos[b + 1] + 0.27 * arm_dir, parent[b + 2] = b + 1;
    pos[b + 3] = pos[b + 2] + 0.25 * arm_dir, parent[b + 3] = b + 2;
    pos[b + 4] = pos[b + 3] + 0.09 * arm_dir, parent[b + 4] = b + 3;
    pos[b + 5] = V(x * 0.1, hip_y, 0), parent[b + 5] = 0;
    pos[b + 6] = V(x * 0.1, hip_y - knee, 0.01), parent[b + 6] = b + 5;
    pos[b + 7] = V(x * 0.1, hip_y - knee - shin, 0), parent[b + 7] = b + 6;
    pos[b + 8] = pos[b + 7] + V(0, -0.06, 0.12), parent[b + 8] = b + 7;
  }
  // World bone frames: identity, or turned arbitrarily (deterministic) for odd rests.
  std::vector<Eigen::Quaterniond> rot(kTestJointCount, Eigen::Quaterniond::Identity());
  if (o.odd_frames)
    for (int j = 0; j < kTestJointCount; ++j)
      rot[j] = Eigen::Quaterniond(
          Eigen::AngleAxisd(0.4 + 0.37 * j, V(std::sin(j * 1.3), std::cos(j * 0.7), 0.5).normalized()));
  Skeleton sk;
  for (int j = 0; j < kTestJointCount; ++j) {
    sk.names.push_back(test_joint_name(o.naming, j));
    sk.parents.push_back(parent[j]);
    sk.gltf_nodes.push_back(j);
    Trs t;
    if (parent[j] < 0) {
      t.translation = pos[j];
      t.rotation = rot[j];
    } else {
      const Eigen::Quaterniond pr = rot[parent[j]];
      t.translation = pr.conjugate() * (pos[j] - pos[parent[j]]);
      t.rotation = pr.conjugate() * rot[j];
    }
    sk.bind_local.push_back(t);
    Eigen::Matrix4d rpw = Eigen::Matrix4d::Identity();
    if (parent[j] < 0) rpw.block<3, 3>(0, 0) = o.root;
    sk.root_parent_world.push_back(rpw);
    sk.deforming.push_back(1);
  }
  sk.default_local = sk.bind_local;
  return sk;
}

}  // namespace tangible::test
