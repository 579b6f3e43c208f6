// Plans built by code for the assembly-instruction tests (before and independent of the reduction).
#pragma once

#include <cmath>

#include "core/plan.h"

namespace tangible::test {

// The release's default kit: 8 joints, one 5-way, one Y and one H splitter (original-system.md).
inline Kit default_test_kit() {
  Kit kit;
  kit.name = "test-default";
  kit.joints = 8;
  const double s = std::sqrt(3.0) / 2.0;
  kit.splitters.push_back({"5-way", 1, {{1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}, {0, 0, 0, 0, 0}});
  kit.splitters.push_back({"Y", 1, {{0.5, s, 0}, {0.5, -s, 0}}, {0, 0}});
  kit.splitters.push_back({"H", 1, {{1, 0, 0}, {0, s, 0.5}, {0, -s, 0.5}}, {0, 0, 0}});
  return kit;
}

inline PlanPart joint_part(const char* label, int parent, int outlet, int joint) {
  PlanPart p;
  p.kind = PartKind::kJoint;
  p.label = label;
  p.parent = parent;
  p.parent_outlet = outlet;
  p.joint = joint;
  return p;
}

inline PlanPart splitter_part(const char* label, int parent, int type, int joint) {
  PlanPart p;
  p.kind = PartKind::kSplitter;
  p.label = label;
  p.parent = parent;
  p.splitter_type = type;
  p.joint = joint;
  return p;
}

inline PlanPart phantom_part(const char* label, int parent, int outlet, int joint) {
  PlanPart p;
  p.kind = PartKind::kSplitter;
  p.label = label;
  p.parent = parent;
  p.parent_outlet = outlet;
  p.phantom = true;
  p.joint = joint;
  return p;
}

// J1 -> S1 (5-way) -> {outlet 2: J2 -> P1 -> J3, outlet 1: J4 -> S2 (Y) -> {outlet 2: J5, outlet 1: J6}}.
// Children are listed out of outlet order on purpose.
inline Plan branching_test_plan() {
  Plan plan;
  plan.kit = default_test_kit();
  plan.parts.push_back(joint_part("J1", -1, 0, 0));       // 0
  plan.parts.push_back(splitter_part("S1", 0, 0, 1));     // 1
  plan.parts.push_back(joint_part("J2", 1, 1, 2));        // 2: outlet index 1 (+y), "outlet 2"
  plan.parts.push_back(phantom_part("P1", 2, 0, 3));      // 3
  plan.parts.push_back(joint_part("J3", 3, 0, 4));        // 4
  plan.parts.push_back(joint_part("J4", 1, 0, 5));        // 5: outlet index 0 (+x), "outlet 1"
  plan.parts.push_back(splitter_part("S2", 5, 1, 6));     // 6
  plan.parts.push_back(joint_part("J5", 6, 1, 7));        // 7
  plan.parts.push_back(joint_part("J6", 6, 0, 8));        // 8
  return plan;
}

}  // namespace tangible::test
