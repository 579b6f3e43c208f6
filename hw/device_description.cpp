#include "hw/device_description.h"

#include <map>
#include <set>

#include "core/device/kit.h"

namespace tangible::hw {

namespace {
// A small palette of distinguishable part colours (sRGB).
constexpr std::array<std::array<uint8_t, 3>, 8> kPalette = {{{230, 25, 75},
                                                             {60, 180, 75},
                                                             {255, 225, 25},
                                                             {0, 130, 200},
                                                             {245, 130, 48},
                                                             {145, 30, 180},
                                                             {70, 240, 240},
                                                             {240, 50, 230}}};
}  // namespace

int DeviceDescription::index_of(uint32_t id) const {
  for (int i = 0; i < static_cast<int>(parts.size()); ++i)
    if (parts[i].id == id) return i;
  return -1;
}

int DeviceDescription::joint_count() const {
  int n = 0;
  for (const DevicePart& p : parts) n += p.kind == PartKind::kJoint;
  return n;
}

uint32_t simulated_part_id(const Plan& plan, int plan_index) {
  // FNV-1a over "tangible:<index>:<label>".
  const std::string key = "tangible:" + std::to_string(plan_index) + ":" + plan.parts.at(plan_index).label;
  uint32_t h = 2166136261u;
  for (unsigned char c : key) h = (h ^ c) * 16777619u;
  return h == 0 ? 1u : h;
}

Result<DeviceDescription> describe_device(const Plan& plan) {
  DeviceDescription d;
  d.link_baud = plan.kit.link_baud;
  d.tx_buffer = plan.kit.link_baud == kPaperLinkBaud ? kPaperTxBuffer : kDiyTxBuffer;
  const int n = static_cast<int>(plan.parts.size());
  std::vector<int> device_index(n, -1);
  // Where a plan part's children plug in: (device parent, port). A phantom forwards its own.
  std::vector<std::pair<int, int>> socket(n, {-1, 0});
  std::set<std::pair<int, int>> used;
  for (int i = 0; i < n; ++i) {
    const PlanPart& p = plan.parts[i];
    const std::string where = "plan part " + std::to_string(i) + " (" + p.label + ")";
    if (p.parent >= i) return Error{where + ": parent " + std::to_string(p.parent) + " is not before it"};
    std::pair<int, int> at{-1, 0};
    if (p.parent >= 0) {
      const PlanPart& parent = plan.parts[p.parent];
      if (parent.kind == PartKind::kSplitter && parent.phantom) {
        at = socket[p.parent];
      } else if (parent.kind == PartKind::kSplitter) {
        const auto& type = plan.kit.splitters.at(parent.splitter_type);
        if (p.parent_outlet < 0 || p.parent_outlet >= static_cast<int>(type.outlet_directions.size()))
          return Error{where + ": outlet " + std::to_string(p.parent_outlet) + " of " + parent.label +
                       " does not exist"};
        at = {device_index[p.parent], p.parent_outlet};
      } else {
        at = {device_index[p.parent], 0};
      }
    }
    if (p.kind == PartKind::kSplitter && p.phantom) {
      socket[i] = at;  // not physical: its single branch plugs where the phantom would
      continue;
    }
    if (!used.insert(at).second)
      return Error{where + ": " +
                   (at.first < 0 ? std::string("a second part plugged into the host")
                                 : "outlet " + std::to_string(at.second) + " of " + d.parts[at.first].label +
                                       " is already taken")};
    DevicePart part;
    part.id = simulated_part_id(plan, i);
    part.kind = p.kind;
    part.label = p.label;
    part.plan_index = i;
    part.parent = at.first;
    part.port = at.second;
    part.colour = kPalette[d.parts.size() % kPalette.size()];
    if (p.kind == PartKind::kSplitter) {
      if (p.splitter_type < 0 || p.splitter_type >= static_cast<int>(plan.kit.splitters.size()))
        return Error{where + ": splitter type " + std::to_string(p.splitter_type) + " is not in kit " +
                     plan.kit.name};
      const SplitterType& type = plan.kit.splitters[p.splitter_type];
      if (type.outlet_directions.empty() || type.outlet_directions.size() > 5)
        return Error{where + ": splitter type " + type.name + " has " +
                     std::to_string(type.outlet_directions.size()) + " outlets (1..5 supported)"};
      part.subtype = p.splitter_type;
      for (int k = 0; k < static_cast<int>(type.outlet_directions.size()); ++k)
        part.outlet_rotations.push_back(outlet_rotation(type, k));
    }
    device_index[i] = static_cast<int>(d.parts.size());
    socket[i] = {device_index[i], 0};
    d.parts.push_back(std::move(part));
  }
  for (size_t a = 0; a < d.parts.size(); ++a)
    for (size_t b = a + 1; b < d.parts.size(); ++b)
      if (d.parts[a].id == d.parts[b].id)
        return Error{"plan: parts " + d.parts[a].label + " and " + d.parts[b].label + " hash to the same id"};
  return d;
}

Status add_free_joints(DeviceDescription& device, int count) {
  if (count < 0) return Error{"free joints: the count must be >= 0"};
  std::vector<int> leaves;  // joint parts nothing is plugged into, last first
  for (int i = static_cast<int>(device.parts.size()) - 1; i >= 0; --i) {
    if (device.parts[i].kind != PartKind::kJoint) continue;
    bool leaf = true;
    for (const DevicePart& c : device.parts) leaf = leaf && c.parent != i;
    if (leaf) leaves.push_back(i);
  }
  if (device.parts.empty()) leaves.push_back(-1);  // the host
  if (count > static_cast<int>(leaves.size()))
    return Error{"free joints: " + std::to_string(count) + " asked for, the device has " +
                 std::to_string(leaves.size()) + " free outlets (a free joint plugs into a leaf joint)"};
  for (int k = 0; k < count; ++k) {
    DevicePart part;
    part.label = "F" + std::to_string(k + 1);
    const std::string key = "tangible:free:" + part.label;  // FNV-1a, like simulated_part_id
    uint32_t h = 2166136261u;
    for (unsigned char c : key) h = (h ^ c) * 16777619u;
    part.id = h == 0 ? 1u : h;
    if (device.index_of(part.id) >= 0) return Error{"free joints: " + part.label + " hashes to a taken id"};
    part.kind = PartKind::kJoint;
    part.parent = leaves[k];
    part.port = 0;
    part.colour = kPalette[device.parts.size() % kPalette.size()];
    device.parts.push_back(std::move(part));
  }
  return {};
}

}  // namespace tangible::hw
