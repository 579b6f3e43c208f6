#include "core/device/device_binding.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <unordered_map>

namespace tangible {

namespace {

std::string describe_plan_part(const Plan& plan, int i) {
  const PlanPart& p = plan.parts[i];
  if (p.kind == PartKind::kJoint) return "joint " + p.label;
  std::string type;
  if (p.splitter_type >= 0 && p.splitter_type < static_cast<int>(plan.kit.splitters.size()))
    type = " (" + plan.kit.splitters[p.splitter_type].name + ")";
  return "splitter " + p.label + type;
}

std::string describe_physical(const Plan& plan, const PhysicalPart& p) {
  char id[16];
  std::snprintf(id, sizeof id, "%08x", p.id);
  if (!p.type_known) return std::string("a part of unknown type (id ") + id + ")";
  if (p.kind == PartKind::kJoint) return std::string("a joint (id ") + id + ")";
  std::string type = "?";
  if (p.splitter_type >= 0 && p.splitter_type < static_cast<int>(plan.kit.splitters.size()))
    type = plan.kit.splitters[p.splitter_type].name;
  return "a " + type + " splitter (id " + id + ")";
}

}  // namespace

DeviceBinding bind_device(const Plan& plan, const std::vector<PhysicalPart>& physical, const BindOptions& options) {
  DeviceBinding out;
  const int n = static_cast<int>(plan.parts.size());
  out.part_ids.assign(n, 0);

  // Where each plan part plugs in, physically: (physical parent plan part, port); phantoms pass theirs on.
  struct Socket {
    int parent = -1;  // plan index of the physical parent, -1 = host
    int port = 0;
  };
  std::vector<Socket> socket(n), below_phantom(n);
  std::map<std::pair<int, int>, int> expected;  // (parent plan part, port) -> plan part
  for (int i = 0; i < n; ++i) {
    const PlanPart& p = plan.parts[i];
    Socket s;
    if (p.parent >= 0 && p.parent < i) {
      const PlanPart& parent = plan.parts[p.parent];
      if (parent.kind == PartKind::kSplitter && parent.phantom)
        s = below_phantom[p.parent];
      else
        s = {p.parent, parent.kind == PartKind::kSplitter ? p.parent_outlet : 0};
    }
    if (p.kind == PartKind::kSplitter && p.phantom) {
      below_phantom[i] = s;
      continue;
    }
    socket[i] = s;
    expected[{s.parent, s.port}] = i;
  }

  // Physical children by (parent id, port).
  std::map<std::pair<uint32_t, int>, std::vector<const PhysicalPart*>> children;
  for (const PhysicalPart& p : physical) children[{p.parent, p.port}].push_back(&p);

  auto where = [&](int parent, int port) -> std::string {
    if (parent < 0) return "host";
    const PlanPart& pp = plan.parts[parent];
    if (pp.kind == PartKind::kSplitter) return pp.label + " outlet " + std::to_string(port + 1);
    return pp.label + " outlet";
  };

  // Walk the plan outwards: a plan part binds when its physical parent bound and the right part sits there.
  std::unordered_map<uint32_t, bool> used;
  for (int i = 0; i < n; ++i) {
    const PlanPart& p = plan.parts[i];
    if (p.kind == PartKind::kSplitter && p.phantom) continue;
    const Socket s = socket[i];
    if (s.parent >= 0 && out.part_ids[s.parent] == 0) continue;  // parent missing: reported there
    const uint32_t parent_id = s.parent < 0 ? 0u : out.part_ids[s.parent];
    auto it = children.find({parent_id, s.port});
    const std::string at = where(s.parent, s.port);
    if (it == children.end() || it->second.empty()) {
      out.differences.push_back(at + ": expected " + describe_plan_part(plan, i) + ", nothing attached");
      continue;
    }
    const PhysicalPart& q = *it->second.front();
    if (it->second.size() > 1)
      out.differences.push_back(at + ": " + std::to_string(it->second.size()) + " parts report this outlet");
    if (!q.type_known) {
      out.differences.push_back(at + ": expected " + describe_plan_part(plan, i) + ", found " +
                                describe_physical(plan, q) + " (waiting for its type)");
      continue;
    }
    const bool same = q.kind == p.kind && (p.kind == PartKind::kJoint || q.splitter_type == p.splitter_type);
    if (!same) {
      out.differences.push_back(at + ": expected " + describe_plan_part(plan, i) + ", found " +
                                describe_physical(plan, q));
      continue;
    }
    out.part_ids[i] = q.id;
    used[q.id] = true;
  }

  // Parts attached where the plan has nothing (only below parts that bound, to keep the list short).
  std::unordered_map<uint32_t, int> plan_of_id;
  for (int i = 0; i < n; ++i)
    if (out.part_ids[i]) plan_of_id[out.part_ids[i]] = i;
  for (const PhysicalPart& q : physical) {
    if (used.count(q.id)) continue;
    int parent_plan = -1;
    if (q.parent != 0) {
      auto pi = plan_of_id.find(q.parent);
      if (pi == plan_of_id.end()) continue;  // below something unexpected: that one is reported
      parent_plan = pi->second;
    }
    if (expected.count({parent_plan, q.port})) continue;  // a mismatch there is already reported
    const bool leaf = std::none_of(physical.begin(), physical.end(), [&](const PhysicalPart& c) { return c.parent == q.id; });
    if (options.accept_free_joints && q.type_known && q.kind == PartKind::kJoint && leaf) {
      out.free_joints.push_back(q.id);
      continue;
    }
    out.differences.push_back(where(parent_plan, q.port) + ": " + describe_physical(plan, q) +
                              " is attached, the plan has nothing there");
  }
  std::sort(out.free_joints.begin(), out.free_joints.end());
  out.bound = out.differences.empty();
  return out;
}

}  // namespace tangible
