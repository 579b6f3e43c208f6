#include "core/humanoid/pose_library.h"

#include <array>
#include <cmath>
#include <numbers>

#include "core/humanoid/humanoid_body.h"

namespace tangible {
namespace {

// The library: every pose by this project, as bone directions in the body frame of humanoid_body.h.
// Limb directions are (out, up, forward): out is away from the body's midline (+x for the left limbs, -x for
// the right), so one triple describes either side. Angles in degrees.
struct Dir {
  double out = 0, up = 0, fwd = 0;
};

struct Limb {
  Dir upper, lower;
  double twist = 0;  // of the upper bone about its direction, degrees (outward roll positive)
};

// Arms are given in the chest frame (the torso after bend/side bend/twist), legs in the hips frame.
struct LibraryPose {
  const char* name;
  double yaw = 0, pitch = 0, roll = 0;        // whole body: turn left, tip forward, lean left
  double bend = 0, side_bend = 0, twist = 0;  // torso on the hips: forward, to the left, turn left
  double head_yaw = 0, head_pitch = 0;        // head on the chest: turn left, nod down
  Limb arm[2] = {{{0.15, -1, 0}, {0.12, -1, 0.15}}, {{0.15, -1, 0}, {0.12, -1, 0.15}}};  // left, right
  Limb leg[2] = {{{0.05, -1, 0}, {0.05, -1, 0}}, {{0.05, -1, 0}, {0.05, -1, 0}}};
  double shrug[2] = {0, 0};  // shoulder raise, degrees
  bool feet_flat = true;     // feet keep the hips' orientation (else they follow the lower legs)
  double lift = 0;           // lowest body joint above the ground, leg lengths (jumps)
};

constexpr Dir kArmDown{0.15, -1, 0}, kArmOut{1, 0, 0}, kArmUp{0.1, 1, 0.05}, kArmFwd{0.05, 0, 1};
constexpr Dir kLegDown{0.05, -1, 0};

LibraryPose mirrored(LibraryPose p, const char* name) {
  p.name = name;
  p.yaw = -p.yaw, p.roll = -p.roll, p.side_bend = -p.side_bend, p.twist = -p.twist, p.head_yaw = -p.head_yaw;
  std::swap(p.arm[0], p.arm[1]);
  std::swap(p.leg[0], p.leg[1]);
  std::swap(p.shrug[0], p.shrug[1]);
  return p;
}

LibraryPose limbs(const char* name, Limb al, Limb ar, Limb ll, Limb lr) {
  LibraryPose p;
  p.name = name;
  p.arm[0] = al, p.arm[1] = ar, p.leg[0] = ll, p.leg[1] = lr;
  return p;
}

std::vector<LibraryPose> make_library() {
  std::vector<LibraryPose> v;
  const Limb arm_down{kArmDown, {0.12, -1, 0.15}}, leg_straight{kLegDown, kLegDown};
  LibraryPose p;
  p.name = "stand";
  v.push_back(p);
  v.push_back(limbs("t-pose", {kArmOut, kArmOut}, {kArmOut, kArmOut}, leg_straight, leg_straight));
  v.push_back(
      limbs("a-pose", {{1, -1, 0}, {1, -1, 0}}, {{1, -1, 0}, {1, -1, 0}}, leg_straight, leg_straight));
  // Walk: contact (heel strike of the left foot) and passing (left foot under the body, right knee up).
  p = limbs("walk-contact-left", {{0.1, -1, -0.3}, {0.1, -1, -0.1}}, {{0.1, -1, 0.35}, {0.05, -0.8, 0.6}},
            {{0.05, -0.94, 0.34}, {0.05, -0.97, 0.25}}, {{0.05, -0.96, -0.28}, {0.05, -0.85, -0.5}});
  p.twist = -6;
  v.push_back(p);
  v.push_back(mirrored(p, "walk-contact-right"));
  p = limbs("walk-passing-left", arm_down, arm_down, leg_straight, {{0.05, -0.9, 0.42}, {0.05, -0.9, -0.4}});
  v.push_back(p);
  v.push_back(mirrored(p, "walk-passing-right"));
  // Run: push-off (left leg extended behind, right thigh high, arms bent) and flight.
  p = limbs("run-push-left", {{0.1, -0.7, 0.6}, {0.05, 0.3, 0.95}}, {{0.1, -0.8, -0.55}, {0.05, -0.1, 1}},
            {{0.05, -0.85, -0.5}, {0.05, -0.6, -0.8}}, {{0.05, -0.45, 0.9}, {0.05, -1, 0.1}});
  p.pitch = 12, p.twist = 8;
  v.push_back(p);
  v.push_back(mirrored(p, "run-push-right"));
  p = limbs("run-flight-left", {{0.1, -0.75, 0.55}, {0.05, 0.3, 0.95}}, {{0.1, -0.8, -0.5}, {0.05, -0.1, 1}},
            {{0.05, -0.7, -0.7}, {0.05, -0.1, -1}}, {{0.05, -0.6, 0.8}, {0.05, -0.9, -0.3}});
  p.pitch = 10, p.lift = 0.12;
  v.push_back(p);
  v.push_back(mirrored(p, "run-flight-right"));
  // Sitting, crouching, kneeling.
  p = limbs("sit-chair", {{0.1, -0.9, 0.4}, {0.05, -0.4, 0.9}}, {{0.1, -0.9, 0.4}, {0.05, -0.4, 0.9}},
            {{0.12, -0.05, 1}, {0.05, -1, 0}}, {{0.12, -0.05, 1}, {0.05, -1, 0}});
  v.push_back(p);
  p = limbs("sit-floor-crossed", {{0.3, -0.9, 0.3}, {-0.1, -0.5, 0.85}},
            {{0.3, -0.9, 0.3}, {-0.1, -0.5, 0.85}}, {{0.75, -0.1, 0.65}, {-0.75, -0.15, 0.6}},
            {{0.75, -0.1, 0.65}, {-0.75, -0.15, 0.6}});
  p.feet_flat = false, p.bend = 15;
  v.push_back(p);
  p = limbs("crouch", {{0.1, -0.4, 0.9}, {0.05, -0.2, 1}}, {{0.1, -0.4, 0.9}, {0.05, -0.2, 1}},
            {{0.25, -0.15, 0.95}, {0.05, -0.95, -0.3}}, {{0.25, -0.15, 0.95}, {0.05, -0.95, -0.3}});
  p.bend = 30;
  v.push_back(p);
  p = limbs("kneel-left", {{0.1, -1, 0.2}, {0.05, -0.7, 0.7}}, arm_down, {{0.05, -1, 0.05}, {0, -0.05, -1}},
            {{0.05, -0.1, 1}, {0.05, -1, 0}});
  p.feet_flat = false;
  v.push_back(p);
  v.push_back(mirrored(p, "kneel-right"));
  p = limbs("kneel-both", {{0.1, -1, 0.2}, {0.05, -0.7, 0.7}}, {{0.1, -1, 0.2}, {0.05, -0.7, 0.7}},
            {{0.05, -1, 0.05}, {0, -0.05, -1}}, {{0.05, -1, 0.05}, {0, -0.05, -1}});
  p.feet_flat = false;
  v.push_back(p);
  // Jumping.
  p = limbs("jump-prepare", {{0.1, -0.6, -0.8}, {0.05, -0.8, -0.6}}, {{0.1, -0.6, -0.8}, {0.05, -0.8, -0.6}},
            {{0.15, -0.6, 0.8}, {0.05, -0.9, -0.45}}, {{0.15, -0.6, 0.8}, {0.05, -0.9, -0.45}});
  p.bend = 35;
  v.push_back(p);
  p = limbs("jump-air", {kArmUp, kArmUp}, {kArmUp, kArmUp}, {{0.1, -0.5, 0.85}, {0.05, -0.9, -0.4}},
            {{0.1, -0.5, 0.85}, {0.05, -0.9, -0.4}});
  p.lift = 0.4, p.feet_flat = false, p.shrug[0] = p.shrug[1] = 15;
  v.push_back(p);
  p = limbs("jump-star", {{0.7, 0.7, 0}, {0.7, 0.7, 0}}, {{0.7, 0.7, 0}, {0.7, 0.7, 0}},
            {{0.45, -0.9, 0}, {0.45, -0.9, 0}}, {{0.45, -0.9, 0}, {0.45, -0.9, 0}});
  p.lift = 0.2, p.feet_flat = false;
  v.push_back(p);
  // Reaching.
  p = limbs("reach-up", {kArmUp, kArmUp}, {kArmUp, kArmUp}, leg_straight, leg_straight);
  p.shrug[0] = p.shrug[1] = 20, p.head_pitch = -20;
  v.push_back(p);
  p = limbs("reach-up-left", {kArmUp, kArmUp}, arm_down, leg_straight, leg_straight);
  p.shrug[0] = 20, p.side_bend = -8;
  v.push_back(p);
  v.push_back(mirrored(p, "reach-up-right"));
  p = limbs("reach-forward", {kArmFwd, kArmFwd}, {kArmFwd, kArmFwd}, leg_straight,
            {{0.05, -0.95, -0.3}, {0.05, -0.9, -0.4}});
  p.bend = 15;
  v.push_back(p);
  p = limbs("reach-side-left", {{1, 0.1, 0}, {1, 0.1, 0.05}}, arm_down, {{0.3, -0.95, 0}, {0.3, -0.95, 0}},
            leg_straight);
  p.side_bend = 15, p.roll = 5;
  v.push_back(p);
  v.push_back(mirrored(p, "reach-side-right"));
  p = limbs("reach-down", {{0.1, -0.7, 0.7}, {0.05, -0.6, 0.8}}, {{0.1, -0.7, 0.7}, {0.05, -0.6, 0.8}},
            {{0.05, -0.95, 0.3}, {0.05, -1, 0}}, {{0.05, -0.95, 0.3}, {0.05, -1, 0}});
  p.bend = 70, p.pitch = 20;
  v.push_back(p);
  // Gestures.
  p = limbs("wave-right", arm_down, {{1, 0.3, 0.1}, {0.15, 1, 0.15}}, leg_straight, leg_straight);
  p.head_yaw = -10;
  v.push_back(p);
  v.push_back(mirrored(p, "wave-left"));
  p = limbs("point-forward-right", arm_down, {{0.05, 0.1, 1}, {0.05, 0.1, 1}}, leg_straight, leg_straight);
  v.push_back(p);
  p = limbs("point-side-left", {{1, 0.2, 0.1}, {1, 0.2, 0.1}}, arm_down, leg_straight, leg_straight);
  p.head_yaw = 60;
  v.push_back(p);
  p = limbs("punch-right", {{0.3, -0.7, 0.6}, {-0.1, 0.9, 0.4}}, {{0.05, 0.05, 1}, {0.05, 0.05, 1}},
            {{0.1, -0.97, 0.25}, {0.05, -0.97, 0.2}}, {{0.1, -0.95, -0.3}, {0.05, -0.9, -0.4}});
  p.twist = 25, p.pitch = 8;
  v.push_back(p);
  v.push_back(mirrored(p, "punch-left"));
  p = limbs("guard", {{0.3, -0.7, 0.6}, {-0.1, 0.9, 0.4}}, {{0.3, -0.7, 0.6}, {-0.1, 0.9, 0.4}},
            {{0.2, -0.97, 0.2}, {0.1, -0.95, 0.2}}, {{0.15, -0.95, -0.25}, {0.05, -0.9, -0.3}});
  p.twist = 15;
  v.push_back(p);
  p = limbs("kick-front-right", {{0.7, -0.5, -0.2}, {0.7, -0.5, 0}}, {{0.7, -0.4, 0.3}, {0.7, -0.4, 0.4}},
            {{0.05, -1, -0.1}, {0.05, -1, -0.1}}, {{0.05, -0.05, 1}, {0.05, 0.1, 1}});
  p.pitch = -10, p.feet_flat = false;
  v.push_back(p);
  p = limbs("kick-side-left", {{0.8, 0.2, 0}, {0.8, 0.2, 0}}, {{0.7, -0.6, 0}, {0.7, -0.6, 0.1}},
            {{1, -0.25, 0}, {1, -0.2, 0}}, leg_straight);
  p.roll = -25, p.feet_flat = false;
  v.push_back(p);
  p = limbs("arms-crossed", {{0.15, -0.8, 0.45}, {-0.9, 0.1, 0.35}}, {{0.15, -0.8, 0.45}, {-0.9, 0.05, 0.4}},
            leg_straight, leg_straight);
  v.push_back(p);
  p = limbs("hands-on-hips", {{0.7, -0.7, -0.15}, {-0.6, -0.6, 0.3}}, {{0.7, -0.7, -0.15}, {-0.6, -0.6, 0.3}},
            {{0.2, -1, 0}, {0.2, -1, 0}}, {{0.2, -1, 0}, {0.2, -1, 0}});
  v.push_back(p);
  p = limbs("shrug", {{0.4, -1, 0.2}, {0.3, -0.2, 0.9}}, {{0.4, -1, 0.2}, {0.3, -0.2, 0.9}}, leg_straight,
            leg_straight);
  p.shrug[0] = p.shrug[1] = 25;
  v.push_back(p);
  p = limbs("carry", {{0.1, -0.6, 0.8}, {-0.3, 0.1, 0.95}}, {{0.1, -0.6, 0.8}, {-0.3, 0.1, 0.95}},
            leg_straight, leg_straight);
  p.pitch = -5;
  v.push_back(p);
  p = limbs("throw-windup-right", {{0.7, 0.3, 0.6}, {0.6, 0.3, 0.7}}, {{0.6, 0.5, -0.6}, {0.1, 1, -0.2}},
            {{0.2, -0.95, 0.3}, {0.1, -0.95, 0.2}}, {{0.2, -0.95, -0.2}, {0.05, -0.9, -0.3}});
  p.twist = -35, p.side_bend = 10;
  v.push_back(p);
  p = limbs("climb-left", {kArmUp, kArmUp}, {{0.2, 0.3, 0.4}, {0.1, 1, 0.2}},
            {{0.1, -0.3, 0.95}, {0.05, -1, 0.1}}, leg_straight);
  p.feet_flat = false;
  v.push_back(p);
  // Looking and leaning.
  p = LibraryPose{};
  p.name = "look-left", p.head_yaw = 60, p.twist = 15;
  v.push_back(p);
  v.push_back(mirrored(p, "look-right"));
  p = LibraryPose{};
  p.name = "look-up", p.head_pitch = -40, p.bend = -8;
  v.push_back(p);
  p = LibraryPose{};
  p.name = "look-down", p.head_pitch = 40, p.bend = 10;
  v.push_back(p);
  p = LibraryPose{};
  p.name = "lean-left", p.side_bend = 25;
  p.arm[1] = {{0.3, -0.95, 0}, {0.3, -0.95, 0}};
  v.push_back(p);
  v.push_back(mirrored(p, "lean-right"));
  p = LibraryPose{};
  p.name = "lean-back", p.bend = -25, p.head_pitch = -10;
  v.push_back(p);
  p = LibraryPose{};
  p.name = "torso-twist-left", p.twist = 45, p.head_yaw = 20;
  p.arm[0] = {{0.5, -0.5, -0.7}, {0.3, -0.3, -0.9}};
  p.arm[1] = {{0.3, -0.5, 0.8}, {-0.3, -0.2, 0.9}};
  v.push_back(p);
  v.push_back(mirrored(p, "torso-twist-right"));
  // Whole-body turns: the body's own orientation changes.
  p = LibraryPose{};
  p.name = "turn-left", p.yaw = 90;
  v.push_back(p);
  p = LibraryPose{};
  p.name = "turn-around", p.yaw = 180;
  v.push_back(p);
  p = LibraryPose{};
  p.name = "bow", p.bend = 40, p.pitch = 15, p.head_pitch = 15;
  v.push_back(p);
  p = LibraryPose{};
  p.name = "bow-deep", p.bend = 70, p.pitch = 20, p.head_pitch = 10;
  p.arm[0] = p.arm[1] = {{0.1, -0.5, 0.85}, {0.1, -0.5, 0.85}};
  v.push_back(p);
  p = limbs("fall-forward", {{0.3, 0.2, 1}, {0.2, 0.1, 1}}, {{0.3, 0.2, 1}, {0.2, 0.1, 1}},
            {{0.1, -0.95, -0.2}, {0.05, -0.7, -0.7}}, {{0.1, -0.95, -0.2}, {0.05, -0.7, -0.7}});
  p.pitch = 60, p.head_pitch = -30, p.feet_flat = false;
  v.push_back(p);
  p = limbs("fall-back", {{0.7, 0.2, -0.6}, {0.7, 0.1, -0.6}}, {{0.7, 0.2, -0.6}, {0.7, 0.1, -0.6}},
            {{0.1, -0.8, 0.6}, {0.05, -0.9, 0.4}}, {{0.1, -0.8, 0.6}, {0.05, -0.9, 0.4}});
  p.pitch = -50, p.head_pitch = 25, p.feet_flat = false;
  v.push_back(p);
  p = LibraryPose{};
  p.name = "lie-back", p.pitch = -90, p.feet_flat = false;
  v.push_back(p);
  p = limbs("lie-front", {{0.4, 1, 0}, {0.3, 0.3, 0.9}}, {{0.4, 1, 0}, {0.3, 0.3, 0.9}}, leg_straight,
            leg_straight);
  p.pitch = 90, p.head_pitch = -30, p.feet_flat = false;
  v.push_back(p);
  p = limbs("lie-side-left", {{0.3, 0.2, 0.9}, {0.2, 0.5, 0.8}}, {{0.2, -1, 0.2}, {0.1, -0.8, 0.5}},
            {{0.05, -0.7, 0.7}, {0.05, -1, 0}}, {{0.05, -0.8, 0.55}, {0.05, -0.9, -0.3}});
  p.roll = 90, p.feet_flat = false;
  v.push_back(p);
  p = limbs("roll-tucked", {{0.3, -0.5, 0.8}, {-0.4, -0.6, 0.6}}, {{0.3, -0.5, 0.8}, {-0.4, -0.6, 0.6}},
            {{0.15, 0.5, 0.85}, {0.05, -0.9, -0.4}}, {{0.15, 0.5, 0.85}, {0.05, -0.9, -0.4}});
  p.pitch = 150, p.bend = 50, p.head_pitch = 40, p.feet_flat = false;
  v.push_back(p);
  p = limbs("roll-side", {kArmUp, kArmUp}, {kArmUp, kArmUp}, leg_straight, leg_straight);
  p.pitch = -90, p.yaw = 0, p.roll = 135, p.feet_flat = false;
  v.push_back(p);
  p = limbs("cartwheel", {kArmUp, {0.6, 0.8, 0}}, {kArmUp, {0.6, 0.8, 0}}, {{0.7, -0.7, 0}, {0.7, -0.7, 0}},
            {{0.7, -0.7, 0}, {0.7, -0.7, 0}});
  p.roll = 100, p.feet_flat = false;
  v.push_back(p);
  p = limbs("dance-arms-up", {{0.5, 0.85, 0}, {0.3, 0.95, 0}}, {{0.5, 0.85, 0}, {0.3, 0.95, 0}},
            {{0.05, -1, 0}, {0.05, -1, 0}}, {{0.2, -0.95, 0.2}, {0.05, -0.9, -0.4}});
  p.roll = 6, p.side_bend = -10;
  v.push_back(p);
  p = LibraryPose{};
  p.name = "idle-weight-shift", p.roll = -4, p.side_bend = 4;
  p.leg[0] = {{0.05, -0.97, 0.2}, {0.05, -0.95, -0.15}};
  v.push_back(p);
  return v;
}

const std::vector<LibraryPose>& library() {
  static const std::vector<LibraryPose> poses = make_library();
  return poses;
}

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Quaterniond about(const Eigen::Vector3d& axis, double degrees) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * kDeg, axis));
}

// Whole-body or torso rotation: turn left (about +y), tip forward (about +x), lean left (about -z).
Eigen::Quaterniond body_rotation(double yaw, double pitch, double roll) {
  return about(Eigen::Vector3d::UnitY(), yaw) * about(Eigen::Vector3d::UnitX(), pitch) *
         about(-Eigen::Vector3d::UnitZ(), roll);
}

// The body-frame rotation of a limb bone from its canonical direction to `d` on side `left`, with twist.
Eigen::Quaterniond limb_rotation(const Dir& d, const Eigen::Vector3d& canonical, bool left, double twist) {
  const Eigen::Vector3d dir = Eigen::Vector3d(left ? d.out : -d.out, d.up, d.fwd).normalized();
  return about(dir, left ? twist : -twist) * from_two_vectors(canonical, dir);
}

BodyPose body_pose_of_library(const LibraryPose& lp) {
  using HB = HumanBone;
  BodyPose bp;
  auto set = [&](HB b, const Eigen::Quaterniond& q) {
    bp.rotation[static_cast<int>(b)] = q.normalized();
    bp.set[static_cast<int>(b)] = 1;
  };
  const Eigen::Quaterniond hips = body_rotation(lp.yaw, lp.pitch, lp.roll);
  set(HB::kHips, hips);
  // The torso's bend spreads over spine, chest and upper chest (a third each; an absent bone's share goes
  // to the next, since it inherits).
  const HB spine_bones[3] = {HB::kSpine, HB::kChest, HB::kUpperChest};
  for (int k = 0; k < 3; ++k) {
    const double f = (k + 1) / 3.0;
    set(spine_bones[k], hips * body_rotation(lp.twist * f, lp.bend * f, lp.side_bend * f));
  }
  const Eigen::Quaterniond chest = hips * body_rotation(lp.twist, lp.bend, lp.side_bend);
  set(HB::kNeck, chest * body_rotation(lp.head_yaw * 0.4, lp.head_pitch * 0.4, 0));
  set(HB::kHead, chest * body_rotation(lp.head_yaw, lp.head_pitch, 0));
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY();
  for (int s = 0; s < 2; ++s) {
    const bool left = s == 0;
    const Eigen::Vector3d out = left ? x : -x;
    const Limb& a = lp.arm[s];
    set(left ? HB::kLeftShoulder : HB::kRightShoulder,
        chest * limb_rotation({1, std::tan(lp.shrug[s] * kDeg), 0}, out, left, 0));
    set(left ? HB::kLeftUpperArm : HB::kRightUpperArm, chest * limb_rotation(a.upper, out, left, a.twist));
    const Eigen::Quaterniond lower = chest * limb_rotation(a.lower, out, left, a.twist);
    set(left ? HB::kLeftLowerArm : HB::kRightLowerArm, lower);
    set(left ? HB::kLeftHand : HB::kRightHand, lower);
    const Limb& l = lp.leg[s];
    set(left ? HB::kLeftUpperLeg : HB::kRightUpperLeg, hips * limb_rotation(l.upper, -y, left, l.twist));
    const Eigen::Quaterniond shin = hips * limb_rotation(l.lower, -y, left, l.twist);
    set(left ? HB::kLeftLowerLeg : HB::kRightLowerLeg, shin);
    set(left ? HB::kLeftFoot : HB::kRightFoot, lp.feet_flat ? hips : shin);
  }
  bp.grounded = true;
  bp.lift = lp.lift;
  return bp;
}

}  // namespace

int library_pose_count() { return static_cast<int>(library().size()); }

std::string_view library_pose_name(int index) {
  return index >= 0 && index < library_pose_count() ? library()[index].name : std::string_view{};
}

std::vector<SamplePose> library_sample_poses(const Skeleton& skeleton, const HumanoidMap& map) {
  std::vector<SamplePose> out;
  if (!map.is_humanoid()) return out;
  const HumanoidRest rest = humanoid_rest(skeleton, map);
  for (int i = 0; i < library_pose_count(); ++i) {
    SamplePose sp;
    sp.clip = -1;
    sp.time = i;
    sp.pose = apply_body_pose(skeleton, map, rest, body_pose_of_library(library()[i]));
    out.push_back(std::move(sp));
  }
  return out;
}

}  // namespace tangible
