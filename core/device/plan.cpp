#include "core/device/plan.h"

namespace tangible {

int Plan::joint_part_count() const {
  int n = 0;
  for (const PlanPart& p : parts) n += p.kind == PartKind::kJoint;
  return n;
}

int Plan::part_driving(int joint) const {
  for (int i = 0; i < static_cast<int>(parts.size()); ++i)
    if (parts[i].kind == PartKind::kJoint && parts[i].joint == joint) return i;
  return -1;
}

}  // namespace tangible
