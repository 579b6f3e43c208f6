#include "core/humanoid/humanoid_recognition.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <string_view>
#include <vector>

#include "core/rig/forward_kinematics.h"

namespace tangible {
namespace {

enum class BoneRole {
  kNone,
  kHips,
  kSpine,
  kNeck,
  kHead,
  kShoulder,
  kUpperArm,
  kLowerArm,
  kHand,
  kUpperLeg,
  kLowerLeg,
  kFoot,
  kToes,
  kWing
};
enum class BoneSide { kCenter, kLeft, kRight };

struct NamedRole {
  BoneRole role = BoneRole::kNone;
  BoneSide side = BoneSide::kCenter;
};

struct RoleWord {
  std::string_view word;
  BoneRole role;
};

// Bone words after side markers, prefixes and trailing digits are removed.
constexpr RoleWord kRoleWords[] = {
    {"hips", BoneRole::kHips},         {"hip", BoneRole::kHips},         {"pelvis", BoneRole::kHips},
    {"spine", BoneRole::kSpine},       {"abdomen", BoneRole::kSpine},    {"chest", BoneRole::kSpine},
    {"upperchest", BoneRole::kSpine},  {"torso", BoneRole::kSpine},      {"waist", BoneRole::kSpine},
    {"neck", BoneRole::kNeck},         {"head", BoneRole::kHead},        {"shoulder", BoneRole::kShoulder},
    {"clavicle", BoneRole::kShoulder}, {"collar", BoneRole::kShoulder},  {"collarbone", BoneRole::kShoulder},
    {"upperarm", BoneRole::kUpperArm}, {"arm", BoneRole::kUpperArm},     {"uparm", BoneRole::kUpperArm},
    {"lowerarm", BoneRole::kLowerArm}, {"forearm", BoneRole::kLowerArm}, {"lowarm", BoneRole::kLowerArm},
    {"elbow", BoneRole::kLowerArm},    {"hand", BoneRole::kHand},        {"wrist", BoneRole::kHand},
    {"upperleg", BoneRole::kUpperLeg}, {"upleg", BoneRole::kUpperLeg},   {"thigh", BoneRole::kUpperLeg},
    {"lowerleg", BoneRole::kLowerLeg}, {"leg", BoneRole::kLowerLeg},     {"shin", BoneRole::kLowerLeg},
    {"calf", BoneRole::kLowerLeg},     {"lowleg", BoneRole::kLowerLeg},  {"knee", BoneRole::kLowerLeg},
    {"foot", BoneRole::kFoot},         {"feet", BoneRole::kFoot},        {"ankle", BoneRole::kFoot},
    {"toes", BoneRole::kToes},         {"toe", BoneRole::kToes},         {"toebase", BoneRole::kToes},
    {"ball", BoneRole::kToes},
};

// Tokens that carry no meaning for the role (rig prefixes).
constexpr std::string_view kIgnoredTokens[] = {"j",  "bip",       "bip01", "bip001", "def", "b",
                                               "c",  "mixamorig", "sk",    "bn",     "jnt", "joint",
                                               "cc", "base",      "bone",  "deform"};
// Tokens that make a bone something else than the human bone its word says: control and helper bones, and
// animal parts ("FrontUpperLeg.L", "BackUpLeg.R", "wing_upper_L").
constexpr std::string_view kDisqualifyingTokens[] = {
    "ik",    "fk",   "mch", "org", "ctrl",     "ctr",  "pole",   "target", "helper",
    "twist", "roll", "end", "nub", "tip",      "top",  "socket", "front",  "back",
    "hind",  "tail", "ear", "fin", "tentacle", "horn", "tgt",    "null"};

bool in(std::string_view s, const std::string_view* begin, const std::string_view* end) {
  return std::find(begin, end, s) != end;
}

NamedRole classify_name(const std::string& raw) {
  std::string_view name = raw;
  if (const size_t colon = name.rfind(':'); colon != std::string_view::npos) name = name.substr(colon + 1);
  std::vector<std::string> tokens(1);
  for (char ch : name) {
    if (std::isalnum(static_cast<unsigned char>(ch)))
      tokens.back() += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    else if (!tokens.back().empty())
      tokens.emplace_back();
  }
  if (tokens.back().empty()) tokens.pop_back();
  NamedRole out;
  std::string core;
  for (std::string t : tokens) {
    if (t == "wing" || t.rfind("wing", 0) == 0) return {BoneRole::kWing, BoneSide::kCenter};
    if (t == "l" || t == "left") {
      out.side = BoneSide::kLeft;
      continue;
    }
    if (t == "r" || t == "right") {
      out.side = BoneSide::kRight;
      continue;
    }
    if (t.size() > 4 && t.rfind("left", 0) == 0)
      out.side = BoneSide::kLeft, t = t.substr(4);
    else if (t.size() > 5 && t.rfind("right", 0) == 0)
      out.side = BoneSide::kRight, t = t.substr(5);
    if (std::all_of(t.begin(), t.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); }))
      continue;
    if (in(t, std::begin(kIgnoredTokens), std::end(kIgnoredTokens))) continue;
    if (in(t, std::begin(kDisqualifyingTokens), std::end(kDisqualifyingTokens))) return {};
    if (t.size() == 1) return {};  // an unknown one-letter marker ("upper_arm_F_L": a front leg)
    core += t;
  }
  while (!core.empty() && std::isdigit(static_cast<unsigned char>(core.back()))) core.pop_back();
  for (const RoleWord& w : kRoleWords)
    if (core == w.word) {
      out.role = w.role;
      const bool sided = w.role >= BoneRole::kShoulder && w.role <= BoneRole::kToes;
      if (sided != (out.side != BoneSide::kCenter)) return {};  // "Neck.L", or an arm without a side
      return out;
    }
  return {};
}

struct Tree {
  const Skeleton* sk = nullptr;
  std::vector<int> depth;
  std::vector<std::vector<int>> children;
  std::vector<Eigen::Vector3d> pos;  // bind world positions

  explicit Tree(const Skeleton& s) : sk(&s), depth(s.joint_count(), 0), children(s.children()) {
    for (int j = 0; j < s.joint_count(); ++j) depth[j] = s.parents[j] < 0 ? 0 : depth[s.parents[j]] + 1;
    Matrix4dVector world;
    forward_kinematics(s, bind_pose(s), world);
    for (const Eigen::Matrix4d& m : world) pos.push_back(m.block<3, 1>(0, 3));
  }
  // a is an ancestor of d (or d itself)
  bool ancestor(int a, int d) const {
    for (; d >= 0; d = sk->parents[d])
      if (d == a) return true;
    return false;
  }
  int lca(int a, int b) const {
    while (a >= 0 && !ancestor(a, b)) a = sk->parents[a];
    return a;
  }
};

constexpr HumanBone side_bone(BoneRole role, bool left) {
  switch (role) {
    case BoneRole::kShoulder:
      return left ? HumanBone::kLeftShoulder : HumanBone::kRightShoulder;
    case BoneRole::kUpperArm:
      return left ? HumanBone::kLeftUpperArm : HumanBone::kRightUpperArm;
    case BoneRole::kLowerArm:
      return left ? HumanBone::kLeftLowerArm : HumanBone::kRightLowerArm;
    case BoneRole::kHand:
      return left ? HumanBone::kLeftHand : HumanBone::kRightHand;
    case BoneRole::kUpperLeg:
      return left ? HumanBone::kLeftUpperLeg : HumanBone::kRightUpperLeg;
    case BoneRole::kLowerLeg:
      return left ? HumanBone::kLeftLowerLeg : HumanBone::kRightLowerLeg;
    case BoneRole::kFoot:
      return left ? HumanBone::kLeftFoot : HumanBone::kRightFoot;
    default:
      return left ? HumanBone::kLeftToes : HumanBone::kRightToes;
  }
}

// Spine, chest and upper chest from the joints strictly between the hips and the neck (or head).
bool assign_spine(const Tree& t, HumanoidMap& m) {
  const int top = m.joint(HumanBone::kNeck) >= 0 ? m.joint(HumanBone::kNeck) : m.joint(HumanBone::kHead);
  std::vector<int> path;
  for (int j = t.sk->parents[top]; j >= 0 && j != m.joint(HumanBone::kHips); j = t.sk->parents[j])
    path.push_back(j);
  std::reverse(path.begin(), path.end());
  const int n = static_cast<int>(path.size());
  if (n == 0) return false;
  m.joint(HumanBone::kSpine) = path[0];
  if (n >= 2) m.joint(HumanBone::kChest) = path[n == 2 ? 1 : n - 2];
  if (n >= 3) m.joint(HumanBone::kUpperChest) = path[n - 1];
  return true;
}

const char* side_word(bool left) { return left ? "left" : "right"; }

HumanoidMap from_names(const Tree& t, std::string* why) {
  const Skeleton& sk = *t.sk;
  const int n = sk.joint_count();
  std::vector<NamedRole> roles(n);
  for (int j = 0; j < n; ++j) roles[j] = classify_name(sk.names[j]);
  // The shallowest joint of a role and side, optionally within (or as an ancestor of) a given joint.
  auto pick = [&](BoneRole role, BoneSide side, int below, int above) {
    int best = -1;
    for (int j = 0; j < n; ++j) {
      if (roles[j].role != role || roles[j].side != side) continue;
      if (below >= 0 && (j == below || !t.ancestor(below, j))) continue;
      if (above >= 0 && (j == above || !t.ancestor(j, above))) continue;
      if (best < 0 || (above >= 0 ? t.depth[j] > t.depth[best] : t.depth[j] < t.depth[best])) best = j;
    }
    return best;
  };
  HumanoidMap m;
  auto fail = [&](const std::string& reason) {
    if (why) *why = reason;
    return HumanoidMap{};
  };
  for (int s = 0; s < 2; ++s) {
    const bool left = s == 0;
    const BoneSide side = left ? BoneSide::kLeft : BoneSide::kRight;
    const int ua = pick(BoneRole::kUpperArm, side, -1, -1);
    if (ua < 0) return fail(std::string("no upper arm named on the ") + side_word(left));
    const int la = pick(BoneRole::kLowerArm, side, ua, -1);
    if (la < 0) return fail(std::string("no lower arm named below the ") + side_word(left) + " upper arm");
    int hand = pick(BoneRole::kHand, side, la, -1);
    if (hand < 0) {
      // No hand bone: palms or fingers hang off the lower arm (RobotExpressive). The only child, or the
      // child with the deepest subtree, plays the hand.
      const auto& ch = t.children[la];
      int best = -1, best_size = -1;
      for (int c : ch) {
        int size = 0;
        for (int j = c; j < n; ++j) size += t.ancestor(c, j);
        if (size > best_size) best = c, best_size = size;
      }
      hand = best;
    }
    if (hand < 0) return fail(std::string("no hand below the ") + side_word(left) + " lower arm");
    const int ul = pick(BoneRole::kUpperLeg, side, -1, -1);
    if (ul < 0) return fail(std::string("no upper leg named on the ") + side_word(left));
    const int ll = pick(BoneRole::kLowerLeg, side, ul, -1);
    if (ll < 0) return fail(std::string("no lower leg named below the ") + side_word(left) + " upper leg");
    int foot = pick(BoneRole::kFoot, side, ll, -1);
    if (foot < 0) foot = pick(BoneRole::kFoot, side, -1, -1);  // a foot hung off the armature
    if (foot < 0 || t.ancestor(foot, ul)) return fail(std::string("no ") + side_word(left) + " foot named");
    m.joint(side_bone(BoneRole::kUpperArm, left)) = ua;
    m.joint(side_bone(BoneRole::kLowerArm, left)) = la;
    m.joint(side_bone(BoneRole::kHand, left)) = hand;
    m.joint(side_bone(BoneRole::kShoulder, left)) = pick(BoneRole::kShoulder, side, -1, ua);
    m.joint(side_bone(BoneRole::kUpperLeg, left)) = ul;
    m.joint(side_bone(BoneRole::kLowerLeg, left)) = ll;
    m.joint(side_bone(BoneRole::kFoot, left)) = foot;
    m.joint(side_bone(BoneRole::kToes, left)) = pick(BoneRole::kToes, side, foot, -1);
  }
  int head = -1;
  for (int j = 0; j < n; ++j) {
    if (roles[j].role != BoneRole::kHead || roles[j].side != BoneSide::kCenter) continue;
    bool in_limb = false;
    for (HumanBone b : {HumanBone::kLeftUpperArm, HumanBone::kRightUpperArm, HumanBone::kLeftUpperLeg,
                        HumanBone::kRightUpperLeg})
      in_limb = in_limb || t.ancestor(m.joint(b), j);
    if (!in_limb && (head < 0 || t.depth[j] < t.depth[head])) head = j;
  }
  if (head < 0) return fail("no head named");
  m.joint(HumanBone::kHead) = head;
  m.joint(HumanBone::kNeck) = pick(BoneRole::kNeck, BoneSide::kCenter, -1, head);
  const int legs = t.lca(m.joint(HumanBone::kLeftUpperLeg), m.joint(HumanBone::kRightUpperLeg));
  int hips = pick(BoneRole::kHips, BoneSide::kCenter, -1, -1);
  if (hips < 0 || !t.ancestor(hips, m.joint(HumanBone::kLeftUpperLeg)) ||
      !t.ancestor(hips, m.joint(HumanBone::kRightUpperLeg)) || !t.ancestor(hips, head))
    hips = legs < 0 ? -1 : t.lca(legs, head);  // the legs' and the head's common ancestor plays the hips
  if (hips < 0) return fail("the legs and the head have no common ancestor (no hips)");
  m.joint(HumanBone::kHips) = hips;
  if (m.joint(HumanBone::kNeck) >= 0 && !t.ancestor(hips, m.joint(HumanBone::kNeck)))
    m.joint(HumanBone::kNeck) = -1;
  if (!assign_spine(t, m)) return fail("no spine joint between the hips and the neck");
  m.source = HumanoidSource::kNames;
  return m;
}

// The main chain from a joint: following the child with the most joints below it.
std::vector<int> main_chain(const Tree& t, int from) {
  const int n = t.sk->joint_count();
  std::vector<int> size(n, 1);
  for (int j = n - 1; j >= 0; --j)
    if (t.sk->parents[j] >= 0) size[t.sk->parents[j]] += size[j];
  std::vector<int> chain{from};
  for (int j = from; !t.children[j].empty();) {
    int best = t.children[j][0];
    for (int c : t.children[j])
      if (size[c] > size[best]) best = c;
    chain.push_back(best);
    j = best;
  }
  return chain;
}

double subtree_top(const Tree& t, int from) {
  double y = t.pos[from].y();
  for (int j = from; j < t.sk->joint_count(); ++j)
    if (t.ancestor(from, j)) y = std::max(y, t.pos[j].y());
  return y;
}

// For a skeleton without usable names: hips with two leg chains and a spine whose branching carries two arm
// chains and a neck/head chain.
HumanoidMap from_tree(const Tree& t) {
  const Skeleton& sk = *t.sk;
  for (int h = 0; h < sk.joint_count(); ++h) {
    const auto& ch = t.children[h];
    if (ch.size() < 3) continue;
    int spine = -1;
    for (int c : ch)
      if (spine < 0 || subtree_top(t, c) > subtree_top(t, spine)) spine = c;
    std::vector<std::vector<int>> legs;
    for (int c : ch) {
      if (c == spine) continue;
      std::vector<int> chain = main_chain(t, c);
      if (chain.size() >= 3 && t.pos[chain.back()].y() < t.pos[h].y()) legs.push_back(chain);
    }
    if (legs.size() != 2) continue;
    // The branching on the spine chain: the first joint with three or more children.
    std::vector<int> up = main_chain(t, spine);
    int branch = -1;
    for (int j : up)
      if (t.children[j].size() >= 3) {
        branch = j;
        break;
      }
    if (branch < 0) continue;
    int neck = -1;
    for (int c : t.children[branch])
      if (neck < 0 || subtree_top(t, c) > subtree_top(t, neck)) neck = c;
    std::vector<std::vector<int>> arms;
    for (int c : t.children[branch]) {
      if (c == neck) continue;
      std::vector<int> chain = main_chain(t, c);
      if (chain.size() >= 3) arms.push_back(chain);
    }
    if (arms.size() != 2) continue;
    const std::vector<int> head_chain = main_chain(t, neck);
    HumanoidMap m;
    m.joint(HumanBone::kHips) = h;
    if (head_chain.size() == 1) {
      m.joint(HumanBone::kHead) = head_chain[0];
    } else {
      m.joint(HumanBone::kNeck) = head_chain[0];
      m.joint(HumanBone::kHead) = head_chain[head_chain.size() == 2 ? 1 : head_chain.size() - 2];
    }
    // Left is up x forward; forward from the toes when the legs have them, else glTF's +Z.
    Eigen::Vector3d forward = Eigen::Vector3d::Zero();
    for (const auto& leg : legs)
      if (leg.size() >= 4) forward += t.pos[leg[3]] - t.pos[leg[2]];
    forward.y() = 0.0;
    if (forward.norm() < 1e-9) forward = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d left_dir = Eigen::Vector3d::UnitY().cross(forward.normalized());
    auto is_left = [&](const std::vector<int>& chain) {
      return (t.pos[chain[1]] - t.pos[h]).dot(left_dir) > 0;
    };
    if (is_left(legs[0]) == is_left(legs[1]) || is_left(arms[0]) == is_left(arms[1])) continue;
    for (const auto& leg : legs) {
      const bool left = is_left(leg);
      m.joint(side_bone(BoneRole::kUpperLeg, left)) = leg[0];
      m.joint(side_bone(BoneRole::kLowerLeg, left)) = leg[1];
      m.joint(side_bone(BoneRole::kFoot, left)) = leg[2];
      if (leg.size() >= 4) m.joint(side_bone(BoneRole::kToes, left)) = leg[3];
    }
    for (const auto& arm : arms) {
      const bool left = is_left(arm);
      size_t k = 0;
      if (arm.size() >= 4 &&
          (t.pos[arm[1]] - t.pos[arm[0]]).norm() < 0.6 * (t.pos[arm[2]] - t.pos[arm[1]]).norm())
        m.joint(side_bone(BoneRole::kShoulder, left)) = arm[k++];
      m.joint(side_bone(BoneRole::kUpperArm, left)) = arm[k];
      m.joint(side_bone(BoneRole::kLowerArm, left)) = arm[k + 1];
      m.joint(side_bone(BoneRole::kHand, left)) = arm[k + 2];
    }
    if (!assign_spine(t, m)) continue;
    m.source = HumanoidSource::kTopology;
    return m;
  }
  return {};
}

bool check_tree(const Tree& t, const HumanoidMap& m, std::string* why) {
  auto fail = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  const Skeleton& sk = *t.sk;
  const std::string missing = missing_required_bones(m);
  if (!missing.empty()) return fail("missing required bones: " + missing);
  for (int i = 0; i < kHumanBoneCount; ++i) {
    const int j = m.joints[i];
    if (j < -1 || j >= sk.joint_count())
      return fail("bone " + std::string(human_bone_name(HumanBone(i))) + ": no such joint");
    for (int k = 0; k < i; ++k)
      if (j >= 0 && m.joints[k] == j) return fail("joint " + sk.names[j] + " plays two human bones");
  }
  auto J = [&](HumanBone b) { return m.joint(b); };
  auto P = [&](HumanBone b) { return t.pos[J(b)]; };
  const int hips = J(HumanBone::kHips), head = J(HumanBone::kHead);
  if (!t.ancestor(hips, head)) return fail("the head is not below the hips in the tree");
  for (int s = 0; s < 2; ++s) {
    const bool left = s == 0;
    const HumanBone ul = side_bone(BoneRole::kUpperLeg, left), ll = side_bone(BoneRole::kLowerLeg, left),
                    ft = side_bone(BoneRole::kFoot, left), ua = side_bone(BoneRole::kUpperArm, left),
                    la = side_bone(BoneRole::kLowerArm, left), hd = side_bone(BoneRole::kHand, left);
    if (!t.ancestor(hips, J(ul)) || !t.ancestor(J(ul), J(ll)))
      return fail(std::string("the ") + side_word(left) + " leg is not a chain from the hips");
    if (t.ancestor(J(ft), J(ll)))
      return fail(std::string("the ") + side_word(left) + " foot is above its leg");
    if (!t.ancestor(hips, J(ua)) || !t.ancestor(J(ua), J(la)) || !t.ancestor(J(la), J(hd)))
      return fail(std::string("the ") + side_word(left) + " arm is not a chain from the upper body");
    for (HumanBone leg : {HumanBone::kLeftUpperLeg, HumanBone::kRightUpperLeg})
      if (t.ancestor(J(leg), J(ua)) || t.ancestor(J(leg), head))
        return fail("an arm or the head hangs off a leg");
    if (t.ancestor(head, J(ua))) return fail("an arm hangs off the head");
  }
  const double torso = (P(HumanBone::kHead) - P(HumanBone::kHips)).norm();
  if (torso <= 0.0) return fail("the head and the hips are at the same place");
  const Eigen::Vector3d up_vec = P(HumanBone::kHead) - P(HumanBone::kHips);
  const double tilt = std::acos(std::clamp(up_vec.y() / torso, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  if (tilt > 45.0)
    return fail("the hips -> head direction is " + std::to_string(static_cast<int>(tilt)) +
                " degrees from up (a horizontal or upside-down body)");
  double leg_len[2], arm_len[2];
  for (int s = 0; s < 2; ++s) {
    const bool left = s == 0;
    const Eigen::Vector3d ul = P(side_bone(BoneRole::kUpperLeg, left)),
                          ll = P(side_bone(BoneRole::kLowerLeg, left)),
                          ft = P(side_bone(BoneRole::kFoot, left)),
                          ua = P(side_bone(BoneRole::kUpperArm, left)),
                          la = P(side_bone(BoneRole::kLowerArm, left)),
                          hd = P(side_bone(BoneRole::kHand, left));
    const double thigh = (ll - ul).norm(), shin = (ft - ll).norm(), upper = (la - ua).norm(),
                 lower = (hd - la).norm();
    if (std::min({thigh, shin, upper, lower}) < 0.05 * torso)
      return fail(std::string("a ") + side_word(left) + " limb segment is degenerate");
    leg_len[s] = thigh + shin;
    arm_len[s] = upper + lower;
    if (leg_len[s] < 0.25 * torso || leg_len[s] > 4.0 * torso)
      return fail(std::string("the ") + side_word(left) + " leg's length is implausible for the torso");
    if (arm_len[s] < 0.2 * torso || arm_len[s] > 4.0 * torso)
      return fail(std::string("the ") + side_word(left) + " arm's length is implausible for the torso");
    if (P(HumanBone::kHips).y() - ft.y() < 0.5 * leg_len[s])
      return fail(std::string("the ") + side_word(left) + " foot is not below the hips");
    if (ua.y() < ul.y() + 0.3 * torso)
      return fail(std::string("the ") + side_word(left) + " upper arm is not above the upper legs");
    if (hd.y() - ft.y() < 0.3 * leg_len[s])
      return fail(std::string("the ") + side_word(left) + " hand reaches the ground (front legs)");
  }
  const Eigen::Vector3d legs_lr = P(HumanBone::kLeftUpperLeg) - P(HumanBone::kRightUpperLeg);
  const Eigen::Vector3d arms_lr = P(HumanBone::kLeftUpperArm) - P(HumanBone::kRightUpperArm);
  if (legs_lr.norm() < 0.02 * torso || arms_lr.dot(legs_lr) <= 0.0)
    return fail("the left and right limbs are not on opposite sides");
  // No wings; no extra long limb (tail, third pair of limbs) on the torso.
  for (int j = 0; j < sk.joint_count(); ++j)
    if (classify_name(sk.names[j]).role == BoneRole::kWing) return fail("it has wings (" + sk.names[j] + ")");
  std::vector<int> torso_joints{hips};
  for (int j = t.sk->parents[head]; j >= 0 && j != hips; j = t.sk->parents[j]) torso_joints.push_back(j);
  std::vector<uint8_t> mapped(sk.joint_count(), 0);
  for (int b = 0; b < kHumanBoneCount; ++b)
    if (m.joints[b] >= 0) mapped[m.joints[b]] = 1;
  for (int tj : torso_joints)
    for (int c : t.children[tj]) {
      bool holds_mapped = false;
      double extent = 0.0;
      int count = 0;
      for (int j = c; j < sk.joint_count(); ++j)
        if (t.ancestor(c, j)) {
          holds_mapped = holds_mapped || mapped[j];
          extent = std::max(extent, (t.pos[j] - t.pos[tj]).norm());
          ++count;
        }
      if (!holds_mapped && count >= 3 && extent > std::max(leg_len[0], leg_len[1]))
        return fail("an extra limb longer than a leg hangs off the torso (" + sk.names[c] + ", " +
                    std::to_string(count) + " joints: a tail or a third pair of limbs)");
    }
  return true;
}

}  // namespace

std::string missing_required_bones(const HumanoidMap& map) {
  std::string out;
  for (int i = 0; i < kHumanBoneCount; ++i)
    if (human_bone_required(HumanBone(i)) && map.joints[i] < 0) {
      if (!out.empty()) out += ", ";
      out += human_bone_name(HumanBone(i));
    }
  return out;
}

bool check_humanoid(const Skeleton& skeleton, const HumanoidMap& map, std::string* why) {
  if (skeleton.joint_count() == 0) {
    if (why) *why = "no joints";
    return false;
  }
  return check_tree(Tree(skeleton), map, why);
}

HumanoidMap recognize_humanoid(const Skeleton& skeleton, std::string* why) {
  if (skeleton.joint_count() < 10) {
    if (why) *why = "too few joints for a humanoid (" + std::to_string(skeleton.joint_count()) + ")";
    return {};
  }
  const Tree t(skeleton);
  std::string names_why, check_why;
  HumanoidMap m = from_names(t, &names_why);
  if (m.is_humanoid()) {
    if (check_tree(t, m, &check_why)) {
      if (why) *why = "recognised from the bone names";
      return m;
    }
    if (why) *why = "named like a humanoid, but " + check_why;
    return {};
  }
  // Only a skeleton whose names say nothing is read from its tree: a named non-humanoid (a fox with
  // "LeftUpperArm" front legs) must not be rescued by its shape.
  int named = 0;
  for (const std::string& n : skeleton.names) named += classify_name(n).role != BoneRole::kNone;
  if (named == 0) {
    m = from_tree(t);
    if (m.is_humanoid() && check_tree(t, m, &check_why)) {
      if (why) *why = "no usable bone names; recognised from the tree and the bind pose";
      return m;
    }
    if (why)
      *why = m.is_humanoid() ? "unnamed, humanoid-shaped tree, but " + check_why
                             : "no humanoid bone names, and no humanoid tree (hips with two legs, a spine "
                               "with two arms and a head)";
    return {};
  }
  if (why) *why = names_why;
  return {};
}

}  // namespace tangible
