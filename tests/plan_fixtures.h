// Kits and device plans built in code, shared by the core, hw, render and bench tests (independent of the
// reduction, so the instruction, binding and simulator tests do not depend on it).
#pragma once

#include <cmath>
#include <string>

#include "core/device/plan.h"

namespace tangible::test {

// The published parts (original-system.md): 5-way, Y and H splitters, `count_each` of each type, with
// outlet directions in the splitter's inlet frame (inlet along +x). `h_side_twist` (radians) is the twist of
// the H splitter's two side outlets (+ and -); 0 in the shipped kit files.
inline Kit published_kit(std::string name, int joints, int count_each, double h_side_twist = 0.0) {
  Kit kit;
  kit.name = std::move(name);
  kit.joints = joints;
  const double s = std::sqrt(3.0) / 2.0;
  kit.splitters.push_back(
      {"5-way", count_each, {{1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}, {0, 0, 0, 0, 0}});
  kit.splitters.push_back({"Y", count_each, {{0.5, s, 0}, {0.5, -s, 0}}, {0, 0}});
  kit.splitters.push_back(
      {"H", count_each, {{1, 0, 0}, {0, s, 0.5}, {0, -s, 0.5}}, {0, h_side_twist, -h_side_twist}});
  return kit;
}

// The release's default kit: 8 joints, one 5-way, one Y and one H splitter.
inline Kit default_test_kit() { return published_kit("test-default", 8, 1); }

inline PlanPart joint_part(const char* label, int parent, int outlet, int joint) {
  PlanPart p;
  p.kind = PartKind::kJoint;
  p.label = label;
  p.parent = parent;
  p.parent_outlet = outlet;
  p.joint = joint;
  return p;
}

// Appends parts to a plan; every part stands for the skeleton joint with its own part index (a stand-in:
// these plans are checked for their tree, not against a rig). Each call returns the new part's index.
struct PlanBuilder {
  Plan plan;
  explicit PlanBuilder(Kit kit) { plan.kit = std::move(kit); }
  int joint(const char* label, int parent, int outlet) { return add(joint_part(label, parent, outlet, next())); }
  int splitter(const char* label, int parent, int outlet, int type) {
    PlanPart p = joint_part(label, parent, outlet, next());
    p.kind = PartKind::kSplitter;
    p.splitter_type = type;
    return add(p);
  }
  int phantom(const char* label, int parent, int outlet) {
    PlanPart p = joint_part(label, parent, outlet, next());
    p.kind = PartKind::kSplitter;
    p.phantom = true;
    return add(p);
  }

 private:
  int next() const { return static_cast<int>(plan.parts.size()); }
  int add(const PlanPart& p) {
    plan.parts.push_back(p);
    return next() - 1;
  }
};

// J1 -> S1 (5-way) -> {outlet 2: J2 -> P1 -> J3, outlet 1: J4 -> S2 (Y) -> {outlet 2: J5, outlet 1: J6}}
// (outlets counted from 1 as the booklet does). Children are listed out of outlet order on purpose.
inline Plan branching_test_plan() {
  PlanBuilder b(default_test_kit());
  const int j1 = b.joint("J1", -1, 0);     // 0
  const int s1 = b.splitter("S1", j1, 0, 0);  // 1
  const int j2 = b.joint("J2", s1, 1);     // 2: outlet index 1 (+y), "outlet 2"
  const int p1 = b.phantom("P1", j2, 0);   // 3
  b.joint("J3", p1, 0);                    // 4
  const int j4 = b.joint("J4", s1, 0);     // 5: outlet index 0 (+x), "outlet 1"
  const int s2 = b.splitter("S2", j4, 0, 1);  // 6
  b.joint("J5", s2, 1);                    // 7
  b.joint("J6", s2, 0);                    // 8
  return b.plan;
}

// The hw tests' kit: 18 joints, two of each splitter, H side outlets twisted by +-0.3 rad.
inline Kit test_kit() { return published_kit("test kit", 18, 2, 0.3); }

// J0 - S0(5-way) - { o0: J1 - J2 ; o1: J3 - S1(Y) - { o0: J4 ; o1: J5 } ; o3: J6 - P0(phantom) - J7 }
// 10 physical parts (8 joints, 2 splitters) + 1 phantom.
inline Plan ten_part_plan() {
  PlanBuilder b(test_kit());
  const int j0 = b.joint("J0", -1, 0);
  const int s0 = b.splitter("S0", j0, 0, 0);
  const int j1 = b.joint("J1", s0, 0);
  b.joint("J2", j1, 0);
  const int j3 = b.joint("J3", s0, 1);
  const int s1 = b.splitter("S1", j3, 0, 1);
  b.joint("J4", s1, 0);
  b.joint("J5", s1, 1);
  const int j6 = b.joint("J6", s0, 3);
  const int p0 = b.phantom("P0", j6, 0);
  b.joint("J7", p0, 0);
  return b.plan;
}

}  // namespace tangible::test
