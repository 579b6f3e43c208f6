#include "core/humanoid/humanoid_body.h"

#include <algorithm>
#include <limits>

namespace tangible {
namespace {

using HB = HumanBone;

Eigen::Quaterniond world_rotation(const Eigen::Matrix4d& m) { return decompose(m).rotation.normalized(); }

bool descends(const Skeleton& sk, int ancestor, int j) {
  for (; j >= 0; j = sk.parents[j])
    if (j == ancestor) return true;
  return false;
}

// The first mapped bone of `candidates`, or -1.
int first_mapped(const HumanoidMap& m, std::initializer_list<HB> candidates) {
  for (HB b : candidates)
    if (m.joint(b) >= 0) return m.joint(b);
  return -1;
}

// The joint a bone points to at rest and its canonical direction (body frame); joint -1 when the bone has
// no direction of its own.
struct BoneAim {
  int to = -1;
  Eigen::Vector3d canonical = Eigen::Vector3d::Zero();
};

BoneAim bone_aim(const HumanoidMap& m, HB b) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY(), left = Eigen::Vector3d::UnitX();
  switch (b) {
    case HB::kSpine:
      return {first_mapped(m, {HB::kChest, HB::kUpperChest, HB::kNeck, HB::kHead}), up};
    case HB::kChest:
      return {first_mapped(m, {HB::kUpperChest, HB::kNeck, HB::kHead}), up};
    case HB::kUpperChest:
      return {first_mapped(m, {HB::kNeck, HB::kHead}), up};
    case HB::kNeck:
      return {m.joint(HB::kHead), up};
    case HB::kLeftShoulder:
      return {m.joint(HB::kLeftUpperArm), left};
    case HB::kLeftUpperArm:
      return {m.joint(HB::kLeftLowerArm), left};
    case HB::kLeftLowerArm:
      return {m.joint(HB::kLeftHand), left};
    case HB::kRightShoulder:
      return {m.joint(HB::kRightUpperArm), -left};
    case HB::kRightUpperArm:
      return {m.joint(HB::kRightLowerArm), -left};
    case HB::kRightLowerArm:
      return {m.joint(HB::kRightHand), -left};
    case HB::kLeftUpperLeg:
      return {m.joint(HB::kLeftLowerLeg), -up};
    case HB::kLeftLowerLeg:
      return {m.joint(HB::kLeftFoot), -up};
    case HB::kRightUpperLeg:
      return {m.joint(HB::kRightLowerLeg), -up};
    case HB::kRightLowerLeg:
      return {m.joint(HB::kRightFoot), -up};
    default:
      return {};
  }
}

// The lower leg a mapped foot should follow when it is not in the lower leg's subtree, else -1.
int hung_foot_leg(const Skeleton& sk, const HumanoidMap& m, HB b) {
  if (b != HB::kLeftFoot && b != HB::kRightFoot) return -1;
  const int leg = m.joint(b == HB::kLeftFoot ? HB::kLeftLowerLeg : HB::kRightLowerLeg);
  return leg >= 0 && !descends(sk, leg, m.joint(b)) ? leg : -1;
}

}  // namespace

int human_parent(HumanBone bone) {
  switch (bone) {
    case HB::kSpine:
      return static_cast<int>(HB::kHips);
    case HB::kChest:
      return static_cast<int>(HB::kSpine);
    case HB::kUpperChest:
      return static_cast<int>(HB::kChest);
    case HB::kNeck:
      return static_cast<int>(HB::kUpperChest);
    case HB::kHead:
      return static_cast<int>(HB::kNeck);
    case HB::kLeftShoulder:
    case HB::kRightShoulder:
      return static_cast<int>(HB::kUpperChest);
    case HB::kLeftUpperArm:
      return static_cast<int>(HB::kLeftShoulder);
    case HB::kRightUpperArm:
      return static_cast<int>(HB::kRightShoulder);
    case HB::kLeftLowerArm:
      return static_cast<int>(HB::kLeftUpperArm);
    case HB::kRightLowerArm:
      return static_cast<int>(HB::kRightUpperArm);
    case HB::kLeftHand:
      return static_cast<int>(HB::kLeftLowerArm);
    case HB::kRightHand:
      return static_cast<int>(HB::kRightLowerArm);
    case HB::kLeftUpperLeg:
    case HB::kRightUpperLeg:
      return static_cast<int>(HB::kHips);
    case HB::kLeftLowerLeg:
      return static_cast<int>(HB::kLeftUpperLeg);
    case HB::kRightLowerLeg:
      return static_cast<int>(HB::kRightUpperLeg);
    case HB::kLeftFoot:
      return static_cast<int>(HB::kLeftLowerLeg);
    case HB::kRightFoot:
      return static_cast<int>(HB::kRightLowerLeg);
    case HB::kLeftToes:
      return static_cast<int>(HB::kLeftFoot);
    case HB::kRightToes:
      return static_cast<int>(HB::kRightFoot);
    default:
      return -1;
  }
}

HumanoidRest humanoid_rest(const Skeleton& sk, const HumanoidMap& m) {
  HumanoidRest r;
  forward_kinematics(sk, bind_pose(sk), r.world);
  auto P = [&](int j) -> Eigen::Vector3d { return r.world[j].block<3, 1>(0, 3); };
  auto PB = [&](HB b) { return P(m.joint(b)); };
  const Eigen::Vector3d x = (PB(HB::kLeftUpperLeg) - PB(HB::kRightUpperLeg)).normalized();
  Eigen::Vector3d y = PB(HB::kHead) - PB(HB::kHips);
  y = (y - y.dot(x) * x).normalized();
  r.body.col(0) = x;
  r.body.col(1) = y;
  r.body.col(2) = x.cross(y);
  r.to_canonical.fill(Eigen::Quaterniond::Identity());
  for (int i = 0; i < kHumanBoneCount; ++i) {
    const HB b = static_cast<HB>(i);
    const int j = m.joints[i];
    if (j < 0) continue;
    const BoneAim aim = bone_aim(m, b);
    if (aim.to >= 0 && (P(aim.to) - P(j)).norm() > 0.0) {
      r.to_canonical[i] = from_two_vectors((P(aim.to) - P(j)).normalized(), r.body * aim.canonical);
    } else {
      // No direction of its own: the nearest mapped human ancestor's turn (parents precede in HumanBone
      // order).
      for (int p = human_parent(b); p >= 0; p = human_parent(static_cast<HB>(p)))
        if (m.joints[p] >= 0) {
          r.to_canonical[i] = r.to_canonical[p];
          break;
        }
    }
  }
  const int n = sk.joint_count();
  r.body_joint.assign(n, 0);
  const int hips = m.joint(HB::kHips);
  for (int j = 0; j < n; ++j) {
    bool body = descends(sk, hips, j);
    for (HB f : {HB::kLeftFoot, HB::kRightFoot}) body = body || descends(sk, m.joint(f), j);
    r.body_joint[j] = body && sk.deforming[j];
  }
  double legs = 0.0;
  for (bool left : {true, false}) {
    const HB ul = left ? HB::kLeftUpperLeg : HB::kRightUpperLeg,
             ll = left ? HB::kLeftLowerLeg : HB::kRightLowerLeg, ft = left ? HB::kLeftFoot : HB::kRightFoot;
    legs += (PB(ll) - PB(ul)).norm() + (PB(ft) - PB(ll)).norm();
  }
  r.leg_length = legs / 2.0;
  r.ground = std::numeric_limits<double>::infinity();
  for (int j = 0; j < n; ++j)
    if (r.body_joint[j]) r.ground = std::min(r.ground, P(j).y());
  if (!std::isfinite(r.ground)) r.ground = PB(HB::kHips).y() - r.leg_length;
  return r;
}

namespace {

// One pass of posed forward kinematics with the hips placed at `hips_world`.
void posed_world(const Skeleton& sk, const HumanoidMap& m, const HumanoidRest& rest,
                 const std::vector<int>& bone_of, const std::vector<Eigen::Quaterniond>& target_rotation,
                 const Eigen::Vector3d& hips_world, Pose& pose, Matrix4dVector& world) {
  const int n = sk.joint_count();
  pose.local = sk.default_local;
  world.resize(n);
  for (int j = 0; j < n; ++j) {
    const Eigen::Matrix4d parent = sk.parents[j] >= 0 ? world[sk.parents[j]] : sk.root_parent_world[j];
    const int b = bone_of[j];
    if (b >= 0) {
      Trs& local = pose.local[j];
      local.rotation = (world_rotation(parent).conjugate() * target_rotation[b]).normalized();
      Eigen::Vector3d p;
      bool place = false;
      if (b == static_cast<int>(HumanBone::kHips)) {
        p = hips_world;
        place = true;
      } else if (const int leg = hung_foot_leg(sk, m, static_cast<HumanBone>(b)); leg >= 0 && leg < j) {
        const Eigen::Vector4d at_rest = rest.world[leg].inverse() * rest.world[j].col(3);
        p = (world[leg] * at_rest).head<3>();
        place = true;
      }
      if (place) local.translation = (parent.inverse() * p.homogeneous()).head<3>();
    }
    world[j] = parent * pose.local[j].matrix();
  }
}

}  // namespace

Pose apply_body_pose(const Skeleton& sk, const HumanoidMap& m, const HumanoidRest& rest, const BodyPose& bp) {
  const int n = sk.joint_count();
  std::vector<int> bone_of(n, -1);
  std::vector<Eigen::Quaterniond> target(kHumanBoneCount, Eigen::Quaterniond::Identity());
  const Eigen::Quaterniond body(rest.body);
  for (int i = 0; i < kHumanBoneCount; ++i) {
    const int j = m.joints[i];
    if (j < 0 || j >= n) continue;
    bone_of[j] = i;
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    for (int p = i; p >= 0; p = human_parent(static_cast<HumanBone>(p)))
      if (bp.set[p]) {
        q = bp.rotation[p];
        break;
      }
    target[i] =
        (body * q * body.conjugate() * rest.to_canonical[i] * world_rotation(rest.world[j])).normalized();
  }
  const int hips = m.joint(HumanBone::kHips);
  Eigen::Vector3d hips_world =
      rest.world[hips].block<3, 1>(0, 3) + rest.body * bp.hips_offset * rest.leg_length;
  Pose pose;
  Matrix4dVector world;
  posed_world(sk, m, rest, bone_of, target, hips_world, pose, world);
  if (bp.grounded) {
    double low = std::numeric_limits<double>::infinity();
    for (int j = 0; j < n; ++j)
      if (rest.body_joint[j]) low = std::min(low, world[j](1, 3));
    if (std::isfinite(low)) {
      hips_world.y() += rest.ground + bp.lift * rest.leg_length - low;
      posed_world(sk, m, rest, bone_of, target, hips_world, pose, world);
    }
  }
  return pose;
}

BodyPose body_pose_of(const Skeleton& sk, const HumanoidMap& m, const HumanoidRest& rest, const Pose& pose) {
  Matrix4dVector world;
  forward_kinematics(sk, pose, world);
  BodyPose bp;
  const Eigen::Quaterniond body(rest.body);
  for (int i = 0; i < kHumanBoneCount; ++i) {
    const int j = m.joints[i];
    if (j < 0 || j >= sk.joint_count()) continue;
    const Eigen::Quaterniond canonical_rest = rest.to_canonical[i] * world_rotation(rest.world[j]);
    const Eigen::Quaterniond q_world = world_rotation(world[j]) * canonical_rest.conjugate();
    bp.rotation[i] = (body.conjugate() * q_world * body).normalized();
    bp.set[i] = 1;
  }
  const int hips = m.joint(HumanBone::kHips);
  if (rest.leg_length > 0)
    bp.hips_offset = rest.body.transpose() *
                     (world[hips].block<3, 1>(0, 3) - rest.world[hips].block<3, 1>(0, 3)) / rest.leg_length;
  return bp;
}

}  // namespace tangible
