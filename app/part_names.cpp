#include "app/part_names.h"

#include <mutex>

#include "core/humanoid/readable_bone_names.h"

namespace tangible::app {

const std::vector<std::string>& bone_labels(const Skeleton& skeleton) {
  // One entry: the window names parts every frame, of one character at a time. Keyed by the skeleton's names,
  // tree and bind translations, so another character (or the same address reused) is never confused with it.
  static std::mutex mutex;
  static std::string key;
  static std::vector<std::string> labels;
  std::string k;
  const int n = skeleton.joint_count();
  const bool bind = static_cast<int>(skeleton.bind_local.size()) == n;
  for (int j = 0; j < n; ++j) {
    k += j < static_cast<int>(skeleton.names.size()) ? skeleton.names[j] : std::string();
    k += '\0' + std::to_string(skeleton.parents[j]);
    if (!bind) continue;
    const Eigen::Vector3d& t = skeleton.bind_local[j].translation;
    k += ':' + std::to_string(t.x()) + ',' + std::to_string(t.y()) + ',' + std::to_string(t.z()) + ';';
  }
  std::lock_guard lock(mutex);
  if (k != key || labels.size() != static_cast<size_t>(skeleton.joint_count())) {
    labels = readable_bone_names(skeleton);
    key = std::move(k);
  }
  return labels;
}

std::string part_display_name(const Plan& plan, int part, const Skeleton* skeleton) {
  if (part < 0 || part >= static_cast<int>(plan.parts.size())) return "part " + std::to_string(part);
  const PlanPart& p = plan.parts[part];
  const bool known_joint = skeleton && p.joint >= 0 && p.joint < skeleton->joint_count();
  const std::string bone = known_joint ? bone_labels(*skeleton)[p.joint] : std::string();
  std::string name = p.label;
  const std::string dot = " \xC2\xB7 ";  // U+00B7 middle dot
  if (p.kind == PartKind::kJoint) {
    if (!bone.empty()) name += dot + bone;
    return name;
  }
  std::string kind = "phantom";
  if (!p.phantom && p.splitter_type >= 0 && p.splitter_type < static_cast<int>(plan.kit.splitters.size()))
    kind = plan.kit.splitters[p.splitter_type].name;
  else if (!p.phantom)
    kind = "splitter";
  name += dot + kind;
  if (!bone.empty()) name += " at " + bone;
  return name;
}

int first_joint_part(const Plan& plan) {
  for (size_t i = 0; i < plan.parts.size(); ++i)
    if (plan.parts[i].kind == PartKind::kJoint) return static_cast<int>(i);
  return 0;
}

}  // namespace tangible::app
