#include "core/device/plan.h"

#include <string>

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

namespace {

std::string plan_field(const char* array, size_t i, const char* field) {
  return std::string(array) + "[" + std::to_string(i) + "]." + field;
}

// "parts[3] (J2)": the part as the user knows it.
std::string plan_part_named(const Plan& plan, int i) {
  const std::string& label = plan.parts[i].label;
  return "parts[" + std::to_string(i) + "]" + (label.empty() ? "" : " (" + label + ")");
}

int plan_outlet_count(const Plan& plan, const PlanPart& p) {
  if (p.kind == PartKind::kJoint || p.phantom) return 1;
  return static_cast<int>(plan.kit.splitters[p.splitter_type].outlet_directions.size());
}

}  // namespace

Status validate_plan(const Plan& plan) {
  const int n = static_cast<int>(plan.parts.size());
  const int joints = static_cast<int>(plan.joint_nodes.size());  // 0: not known
  const int types = static_cast<int>(plan.kit.splitters.size());
  auto fail = [](const std::string& field, const std::string& what) { return Error{field + ": " + what}; };
  if (n == 0) return fail("parts", "the plan has no parts");
  for (int i = 0; i < n; ++i) {
    const PlanPart& p = plan.parts[i];
    if (p.parent < -1 || p.parent >= i)
      return fail(plan_field("parts", i, "parent"), std::to_string(p.parent) + " is not an earlier part");
    if (p.parent == -1 && i != 0)
      return fail(plan_field("parts", i, "parent"),
                  "-1 makes " + plan_part_named(plan, i) + " a second base part (only parts[0] is the base)");
    const int lowest_joint = p.kind == PartKind::kJoint ? 0 : -1;
    if (p.joint < lowest_joint || (joints > 0 && p.joint >= joints))
      return fail(plan_field("parts", i, "joint"),
                  std::to_string(p.joint) + " is not a skeleton joint" +
                      (joints > 0 ? " (the skeleton has " + std::to_string(joints) + ")" : std::string()));
    if (p.kind == PartKind::kJoint && p.phantom)
      return fail(plan_field("parts", i, "phantom"), "a joint cannot be a phantom");
    if (p.kind == PartKind::kSplitter && (p.splitter_type < (p.phantom ? -1 : 0) || p.splitter_type >= types))
      return fail(plan_field("parts", i, "splitter_index"),
                  std::to_string(p.splitter_type) + " is not a splitter type of kit '" + plan.kit.name +
                      "' (it has " + std::to_string(types) + ")");
    if (p.parent >= 0) {
      const int outlets = plan_outlet_count(plan, plan.parts[p.parent]);
      if (p.parent_outlet < 0 || p.parent_outlet >= outlets)
        return fail(plan_field("parts", i, "parent_outlet"),
                    std::to_string(p.parent_outlet) + " is not an outlet of part " +
                        std::to_string(p.parent) + " (it has " + std::to_string(outlets) + ")");
    }
  }
  // The physical device: a part below a phantom plugs where the phantom plugs.
  int physical_base = -1;
  std::vector<std::vector<int>> taken(n);  // per physical part, per outlet: the physical part plugged in
  for (int i = 0; i < n; ++i) {
    if (plan.parts[i].phantom) continue;
    int parent = plan.parts[i].parent, outlet = plan.parts[i].parent_outlet;
    while (parent >= 0 && plan.parts[parent].phantom) {
      outlet = plan.parts[parent].parent_outlet;
      parent = plan.parts[parent].parent;
    }
    if (parent < 0) {
      if (physical_base >= 0)
        return fail(plan_field("parts", i, "parent"), "with phantoms removed, " + plan_part_named(plan, i) +
                                                          " is a second base beside " +
                                                          plan_part_named(plan, physical_base));
      physical_base = i;
      continue;
    }
    std::vector<int>& used = taken[parent];
    used.resize(plan_outlet_count(plan, plan.parts[parent]), -1);
    if (used[outlet] >= 0)
      return fail(plan_field("parts", i, "parent_outlet"),
                  plan_part_named(plan, i) + " and " + plan_part_named(plan, used[outlet]) +
                      " both plug into outlet " + std::to_string(outlet + 1) + " of " +
                      plan_part_named(plan, parent));
    used[outlet] = i;
  }
  if (physical_base < 0) return fail("parts", "every part is a phantom: there is no physical part");
  for (size_t s = 0; s < plan.samples.size(); ++s) {
    const PlanSample& sample = plan.samples[s];
    if (!sample.device_rotations.empty() && static_cast<int>(sample.device_rotations.size()) != n)
      return fail(
          plan_field("samples", s, "device_rotations"),
          std::to_string(sample.device_rotations.size()) + " rotations for " + std::to_string(n) + " parts");
    if (joints > 0 && static_cast<int>(sample.local_rotations.size()) != joints)
      return fail(plan_field("samples", s, "rotations"), std::to_string(sample.local_rotations.size()) +
                                                             " rotations for " + std::to_string(joints) +
                                                             " joints");
  }
  for (size_t a = 0; a < plan.attachments.size(); ++a) {
    const PlanAttachment& at = plan.attachments[a];
    for (auto [field, joint] : {std::pair<const char*, int>{"joint", at.joint}, {"anchor", at.anchor}})
      if (joint < 0 || (joints > 0 && joint >= joints))
        return fail(plan_field("attachments", a, field), std::to_string(joint) + " is not a skeleton joint");
  }
  return {};
}

}  // namespace tangible
