// Devices built in code for the hw tests: a kit with the three splitter types and a 10-part plan.
#pragma once

#include <cmath>

#include "core/plan.h"

namespace tangible::test {

inline Kit test_kit() {
  Kit kit;
  kit.name = "test kit";
  kit.joints = 18;
  const double s = std::sqrt(3.0) / 2;
  kit.splitters.push_back(
      {"5-way", 2, {{1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}, {0, 0, 0, 0, 0}});
  kit.splitters.push_back({"Y", 2, {{0.5, s, 0}, {0.5, -s, 0}}, {0, 0}});
  kit.splitters.push_back({"H", 2, {{1, 0, 0}, {0, s, 0.5}, {0, -s, 0.5}}, {0, 0.3, -0.3}});
  return kit;
}

// J0 - S0(5-way) - { o0: J1 - J2 ; o1: J3 - S1(Y) - { o0: J4 ; o1: J5 } ; o3: J6 - P0(phantom) - J7 }
// 10 physical parts (8 joints, 2 splitters) + 1 phantom.
inline Plan ten_part_plan() {
  Plan plan;
  plan.kit = test_kit();
  auto add = [&](PartKind kind, const char* label, int parent, int outlet, int type = -1,
                 bool phantom = false) {
    PlanPart p;
    p.kind = kind;
    p.label = label;
    p.parent = parent;
    p.parent_outlet = outlet;
    p.splitter_type = type;
    p.phantom = phantom;
    p.joint = static_cast<int>(plan.parts.size());
    plan.parts.push_back(p);
    return static_cast<int>(plan.parts.size()) - 1;
  };
  const int j0 = add(PartKind::kJoint, "J0", -1, 0);
  const int s0 = add(PartKind::kSplitter, "S0", j0, 0, 0);
  const int j1 = add(PartKind::kJoint, "J1", s0, 0);
  add(PartKind::kJoint, "J2", j1, 0);
  const int j3 = add(PartKind::kJoint, "J3", s0, 1);
  const int s1 = add(PartKind::kSplitter, "S1", j3, 0, 1);
  add(PartKind::kJoint, "J4", s1, 0);
  add(PartKind::kJoint, "J5", s1, 1);
  const int j6 = add(PartKind::kJoint, "J6", s0, 3);
  const int p0 = add(PartKind::kSplitter, "P0", j6, 0, -1, true);
  add(PartKind::kJoint, "J7", p0, 0);
  return plan;
}

}  // namespace tangible::test
