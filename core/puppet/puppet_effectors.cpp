#include "core/puppet/puppet_effectors.h"

#include "core/rig/forward_kinematics.h"

namespace tangible {

std::vector<PuppetEffector> puppet_effectors(const Plan& plan, const Skeleton& skeleton) {
  const int P = static_cast<int>(plan.parts.size());
  const int J = skeleton.joint_count();
  // A joint part has a joint part below it when some joint part's ancestor chain reaches it.
  std::vector<uint8_t> has_joint_below(P, 0);
  for (int p = 0; p < P; ++p) {
    if (plan.parts[p].kind != PartKind::kJoint) continue;
    for (int a = plan.parts[p].parent; a >= 0 && a < P; a = plan.parts[a].parent) has_joint_below[a] = 1;
  }
  Matrix4dVector bind_world;
  forward_kinematics(skeleton, bind_pose(skeleton), bind_world);
  std::vector<PuppetEffector> out;
  for (int p = 0; p < P; ++p) {
    const PlanPart& part = plan.parts[p];
    if (part.kind != PartKind::kJoint || has_joint_below[p] || part.joint < 0 || part.joint >= J) continue;
    PuppetEffector e;
    e.part = p;
    for (int a = p; a >= 0 && a < P; a = plan.parts[a].parent) {
      const PlanPart& q = plan.parts[a];
      if (q.kind == PartKind::kSplitter) {
        if (!q.phantom) break;
        continue;
      }
      if (q.joint < 0 || q.joint >= J) break;
      e.chain_parts.push_back(a);
      e.chain_bones.push_back(q.joint);
    }
    // The tip: the farthest deforming joint in the subtree of the leaf's bone.
    const int bone = part.joint;
    std::vector<uint8_t> below(J, 0);
    below[bone] = 1;
    int tip = bone;
    double best = -1.0;
    for (int j = bone; j < J; ++j) {
      if (j != bone && (skeleton.parents[j] < 0 || !below[skeleton.parents[j]])) continue;
      below[j] = 1;
      if (j != bone && !skeleton.deforming.empty() && !skeleton.deforming[j]) continue;
      const double d = (bind_world[j].block<3, 1>(0, 3) - bind_world[bone].block<3, 1>(0, 3)).norm();
      if (d > best + 1e-12) {
        best = d;
        tip = j;
      }
    }
    e.joint = tip;
    e.name = part.label + " " + skeleton.names[tip];
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace tangible
