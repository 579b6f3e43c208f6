// humanoid_body: a humanoid's rest pose in a body frame, and poses written as rotations of the human bones
// relative to a canonical T-pose in that frame. The pose library writes poses this way and humanoid
// retargeting transfers them, so neither depends on a character's own rest pose (T-pose, A-pose, odd).
//
// Body frame (from the bind pose): x = the character's left (left upper leg - right upper leg), y = up
// (hips -> head, made orthogonal to x), z = forward (x cross y); right-handed, unitless directions.
// Canonical T-pose: spine, chest, upper chest and neck along +y; left shoulder, upper arm and lower arm along
// +x, the right ones along -x; upper and lower legs along -y. A bone's canonical rest orientation is its bind
// world rotation turned by the shortest rotation from its bind direction (joint -> next human bone) to the
// canonical one; bones without such a direction (hips, head, hands, feet, toes) take their parent bone's
// turn.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "core/rig/forward_kinematics.h"
#include "core/rig/humanoid_map.h"
#include "core/rig/pose.h"
#include "core/rig/skeleton.h"

namespace tangible {

struct HumanoidRest {
  Eigen::Matrix3d body = Eigen::Matrix3d::Identity();  // world rotation; columns = body x, y, z (above)
  Matrix4dVector world;                                // #J bind world matrices
  // Per human bone (unmapped: identity): world rotation from the bone's bind orientation to its canonical
  // rest orientation.
  std::array<Eigen::Quaterniond, kHumanBoneCount> to_canonical;
  std::vector<uint8_t> body_joint;  // #J: 1 for the joints that belong to the body (the hips' subtree and
                                    // mapped feet hung off the armature), deforming ones only
  double leg_length = 0.0;          // mean of both legs' upper + lower leg length, file units
  double ground = 0.0;              // lowest bind height (world y) of a body joint
};

// Input: a skeleton and a map with the 15 required bones (check_humanoid passes).
HumanoidRest humanoid_rest(const Skeleton& skeleton, const HumanoidMap& map);

// A pose in the body frame.
struct BodyPose {
  // Per human bone: the rotation, in body-frame coordinates, from the canonical rest orientation to the posed
  // world orientation (identity everywhere: the canonical T-pose). Only entries with set = 1 are given;
  // a mapped bone without one keeps the rotation of its nearest given human ancestor (rigid to it).
  std::array<Eigen::Quaterniond, kHumanBoneCount> rotation;
  std::array<uint8_t, kHumanBoneCount> set{};
  Eigen::Vector3d hips_offset =
      Eigen::Vector3d::Zero();  // hips displacement from bind, body frame, in leg lengths
  bool grounded = false;  // true: shift vertically so the lowest body joint is `lift` leg lengths above the
                          // bind ground (hips_offset's vertical part is then ignored)
  double lift = 0.0;

  BodyPose() { rotation.fill(Eigen::Quaterniond::Identity()); }
};

// The full #J pose of `skeleton` for a body pose: mapped bones take their posed world rotation (translations
// at default; a foot that is not below its lower leg follows the lower leg's end rigidly); every other joint
// keeps its default local transform.
Pose apply_body_pose(const Skeleton& skeleton, const HumanoidMap& map, const HumanoidRest& rest,
                     const BodyPose& body_pose);

// The body pose of a pose of `skeleton` (every mapped bone set; hips_offset from the hips' displacement;
// grounded = false). apply_body_pose(body_pose_of(p)) reproduces p's mapped bones' world rotations.
BodyPose body_pose_of(const Skeleton& skeleton, const HumanoidMap& map, const HumanoidRest& rest,
                      const Pose& pose);

// The human bone whose rotation a bone inherits when it is not given (hips: -1; fingers, eyes, jaw: -1).
int human_parent(HumanBone bone);

}  // namespace tangible
