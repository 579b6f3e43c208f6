#include "core/reduction/joint_reach.h"

namespace tangible {

JointReach joint_reach(const Plan& plan) {
  JointReach reach;
  reach.type = plan.kit.joint;
  if (reach.type.unrestricted()) return reach;
  for (const PlanPart& p : plan.parts) {
    if (p.kind != PartKind::kJoint || p.joint < 0) continue;
    reach.bones.push_back(p.joint);
    reach.pre.push_back(p.pre);
    reach.post.push_back(p.post);
  }
  return reach;
}

}  // namespace tangible
