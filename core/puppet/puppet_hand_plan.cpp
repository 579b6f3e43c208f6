#include "core/puppet/puppet_hand_plan.h"

#include "core/pose_space/pose_space_rigid.h"
#include "core/pose_space/pose_space_samples.h"

namespace tangible {

Plan puppet_hand_plan(const Skeleton& skeleton) {
  const int J = skeleton.joint_count();
  const auto deforms = [&](int j) { return skeleton.deforming.empty() || skeleton.deforming[j] != 0; };
  const std::vector<std::vector<int>> children = skeleton.children();
  std::vector<uint8_t> is_part(J, 0);
  for (int j = 0; j < J; ++j) is_part[j] = deforms(j) && !children[j].empty();
  // The nearest ancestor that is a part (-1: none), and how many parts have it as theirs.
  std::vector<int> above(J, -1), part_children(J, 0);
  for (int j = 0; j < J; ++j) {
    int a = skeleton.parents[j];
    while (a >= 0 && !is_part[a]) a = skeleton.parents[a];
    above[j] = a;
    if (is_part[j] && a >= 0) ++part_children[a];
  }
  const Pose bind = bind_pose(skeleton);
  Plan plan;
  plan.kit.name = "by hand";
  std::vector<int> part_of(J, -1), splitter_of(J, -1);
  int joints = 0, splitters = 0;
  for (int j = 0; j < J; ++j) {  // parents come before children in a Skeleton
    if (!is_part[j]) continue;
    PlanPart part;
    part.kind = PartKind::kJoint;
    part.label = std::to_string(++joints);
    part.label.insert(part.label.begin(), 'J');
    part.joint = j;
    part.pre = bind.local[j].rotation.normalized();
    const int a = above[j];
    if (a >= 0) part.parent = splitter_of[a] >= 0 ? splitter_of[a] : part_of[a];
    part_of[j] = static_cast<int>(plan.parts.size());
    plan.parts.push_back(part);
    if (part_children[j] >= 2) {
      PlanPart s;
      s.kind = PartKind::kSplitter;
      s.label = std::to_string(++splitters);
      s.label.insert(s.label.begin(), 'S');
      s.joint = j;
      s.parent = part_of[j];
      splitter_of[j] = static_cast<int>(plan.parts.size());
      plan.parts.push_back(s);
    }
  }
  // Outlets of a splitter: one per child part, in order.
  std::vector<int> next_outlet(plan.parts.size(), 0);
  for (PlanPart& p : plan.parts)
    if (p.parent >= 0 && plan.parts[p.parent].kind == PartKind::kSplitter)
      p.parent_outlet = next_outlet[p.parent]++;
  return plan;
}

Result<PuppetSession> make_hand_puppet(const Rig& rig, Plan& plan) {
  plan = puppet_hand_plan(rig.skeleton);
  if (plan.joint_part_count() == 0)
    return Error("puppet: nothing to pose (no deforming bone with a child in the skeleton)");
  auto rt = make_retarget(plan, rig.skeleton);
  if (!rt) return Error("puppet: " + rt.error());
  PoseSpaceSamples none;
  none.joint_count = rig.skeleton.joint_count();
  none.controlled = rt->bones;
  const Pose bind = bind_pose(rig.skeleton);
  for (const Trs& t : bind.local) none.rest.push_back(t.rotation.normalized());
  none.fill.assign(none.joint_count, 0);  // nothing is filled: the other bones keep their bind rotation
  auto rigid = std::make_shared<PoseSpaceRigid>();
  if (Status s = rigid->build(none); !s) return Error("puppet: " + s.error());
  return PuppetSession::create(rig, plan, "", rigid, false);
}

}  // namespace tangible
