#include "core/device/assembly_steps.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

namespace tangible {
namespace {

std::string degrees(double radians) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f°", radians * 180.0 / std::numbers::pi);
  return std::string(buf) == "-0°" ? "0°" : buf;
}

std::string fallback_label(const Plan& plan, int part) {
  const PlanPart& p = plan.parts[part];
  if (!p.label.empty()) return p.label;
  return (p.kind == PartKind::kJoint ? "J#" : "S#") + std::to_string(part);
}

}  // namespace

std::string part_kind_name(const Plan& plan, int part) {
  const PlanPart& p = plan.parts.at(part);
  if (p.kind == PartKind::kJoint) return "joint";
  if (p.phantom) return "phantom splitter";
  return plan.kit.splitters.at(p.splitter_type).name + " splitter";
}

Result<AssemblyInstructions> assembly_steps(const Plan& plan, const Skeleton* skeleton,
                                            const AssemblyOptions& options) {
  const int n = static_cast<int>(plan.parts.size());
  if (skeleton) {
    for (int i = 0; i < n; ++i)
      if (plan.parts[i].joint >= skeleton->joint_count())
        return Error{"plan: parts[" + std::to_string(i) + "].joint (" + plan.parts[i].label + "): joint " +
                     std::to_string(plan.parts[i].joint) + " is not in the rig (" +
                     std::to_string(skeleton->joint_count()) + " joints)"};
  }

  // Physical parent and outlet of every part: climb through phantoms.
  std::vector<int> phys_parent(n, -1), phys_outlet(n, 0);
  for (int i = 0; i < n; ++i) {
    int parent = plan.parts[i].parent, outlet = plan.parts[i].parent_outlet;
    while (parent >= 0 && plan.parts[parent].phantom) {
      outlet = plan.parts[parent].parent_outlet;
      parent = plan.parts[parent].parent;
    }
    phys_parent[i] = parent;
    phys_outlet[i] = parent >= 0 ? outlet : 0;
  }
  std::vector<std::vector<int>> children(n);
  std::vector<int> bases;
  for (int i = 0; i < n; ++i) {
    if (plan.parts[i].phantom) continue;
    (phys_parent[i] < 0 ? bases : children[phys_parent[i]]).push_back(i);
  }
  // validate_plan guarantees one physical base and one physical part per outlet.
  for (int i = 0; i < n; ++i)
    std::stable_sort(children[i].begin(), children[i].end(),
                     [&](int a, int b) { return phys_outlet[a] < phys_outlet[b]; });

  AssemblyInstructions out;
  for (const PlanPart& p : plan.parts) out.phantom_count += p.phantom;
  // Depth first: finish a branch (a leg, the tail) before starting the next, outlets in number order.
  std::function<void(int)> visit = [&](int i) {
    const PlanPart& p = plan.parts[i];
    AssemblyStep s;
    s.part = i;
    s.parent_part = phys_parent[i];
    s.parent_outlet = phys_outlet[i];
    s.label = fallback_label(plan, i);
    s.kind_name = part_kind_name(plan, i);
    if (skeleton && p.joint >= 0)
      s.bone = static_cast<int>(options.bone_names.size()) == skeleton->joint_count() ? options.bone_names[p.joint]
                                                                                   : skeleton->names[p.joint];
    if (s.parent_part < 0) {
      s.text = "Start with " + s.kind_name + " " + s.label + ": it is the base of the device.";
    } else {
      const PlanPart& q = plan.parts[s.parent_part];
      s.parent_label = fallback_label(plan, s.parent_part);
      const std::string where = q.kind == PartKind::kJoint
                                    ? "the outlet of joint " + s.parent_label
                                    : "outlet " + std::to_string(s.parent_outlet + 1) + " of " +
                                          plan.kit.splitters[q.splitter_type].name + " splitter " +
                                          s.parent_label;
      s.text = "Plug " + s.kind_name + " " + s.label + " into " + where + ".";
    }
    if (p.kind == PartKind::kJoint) {
      if (!s.bone.empty()) s.text += " It drives the bone \"" + s.bone + "\".";
      s.rest = drawn_joint_angles(p.rest_rotation, plan.kit.joint);
      const std::pair<const char*, double> angles[] = {{"twist 1", s.rest.twist1},
                                                       {"bend A", s.rest.bend_a},
                                                       {"bend B", s.rest.bend_b},
                                                       {"twist 2", s.rest.twist2}};
      std::string list;
      for (const auto& [name, value] : angles) {
        if (std::abs(value) <= options.rest_tolerance) continue;
        list += (list.empty() ? "" : ", ") + std::string(name) + " to " + degrees(value);
      }
      s.set_rest = !list.empty();
      if (s.set_rest)
        s.rest_text = "Set " + s.label + " to its rest pose: " + list + " (leave the other angles at 0°).";
    } else if (!s.bone.empty()) {
      s.text += " It branches at \"" + s.bone + "\".";
    }
    out.steps.push_back(std::move(s));
    for (int c : children[i]) visit(c);
  };
  visit(bases[0]);

  BillLine joints{"joint", 0, plan.kit.joints, {}};
  std::vector<BillLine> splitters;
  for (const SplitterType& t : plan.kit.splitters)
    splitters.push_back({t.name + " splitter", 0, t.count, {}});
  for (const AssemblyStep& s : out.steps) {
    const PlanPart& p = plan.parts[s.part];
    BillLine& line = p.kind == PartKind::kJoint ? joints : splitters[p.splitter_type];
    ++line.count;
    line.labels.push_back(s.label);
  }
  out.bill.push_back(std::move(joints));
  for (BillLine& l : splitters) out.bill.push_back(std::move(l));
  return out;
}

}  // namespace tangible
