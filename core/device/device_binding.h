// bind_device: matches the physical tree of parts (from the topology: part kinds, splitter types, parent
// ids and ports) to the plan's tree, so that each plan part knows which physical part drives it.
//
// The match is positional, from the host outwards: the part plugged into the host must be the plan's
// base part, and the part in outlet k of a physical part must be the plan part in that outlet. Phantom
// splitters are not physical: the plan part below a phantom is expected where the phantom would plug in.
// Joints are interchangeable, so any joint in the right place binds. When the trees differ, every
// difference is listed in words against the plan's labels and the instructions' 1-based outlet numbers,
// e.g. "S1 outlet 3: expected joint J4, nothing attached".
//
// Free joints: with BindOptions::accept_free_joints, a joint part plugged where the plan has nothing (beside
// the plan's tree: an outlet the plan leaves empty, the outlet of a plan leaf, or the host when the plan is
// empty), with nothing plugged into it, is not a difference but a free joint: it drives no bone, and its
// angles go to what core/device/morph_mapping.h maps them to (blend shapes).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/device/plan.h"

namespace tangible {

// One physical part as the topology reports it (plain data; the app converts hw::DeviceState to this).
struct PhysicalPart {
  uint32_t id = 0;          // non-zero part id
  bool type_known = false;  // false until the part's TYPE message arrived
  PartKind kind = PartKind::kJoint;
  int splitter_type = -1;  // splitters: index into the plan's Kit::splitters
  uint32_t parent = 0;     // parent part id, 0 = plugged into the host
  int port = 0;            // 0-based outlet of the parent (0 below a joint or the host)
};

struct DeviceBinding {
  bool bound = false;                    // the whole plan is present and nothing else (but free joints)
  std::vector<uint32_t> part_ids;        // #plan parts: physical id bound to each plan part, 0 = none/phantom
  std::vector<std::string> differences;  // empty when bound; user-facing sentences
  std::vector<uint32_t> free_joints;     // ids of the free joints, increasing (MorphSourceKind::kFreeJoint order)
};

struct BindOptions {
  bool accept_free_joints = false;  // see above; false: an extra joint is a difference like any extra part
};

// Inputs:  plan      parents before children
//          physical  attached parts, any order
//          options   whether free joints are accepted
DeviceBinding bind_device(const Plan& plan, const std::vector<PhysicalPart>& physical,
                          const BindOptions& options = {});

}  // namespace tangible
