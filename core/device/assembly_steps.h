// assembly_steps: the order in which a user builds the device of a plan, one step per physical part,
// from the base outward, with the sentence that says where each part plugs in, the rest angles to set,
// and the bill of parts.
//
// Phantom splitters are not physical: a part below a phantom plugs into the outlet the phantom was
// plugged into (phantoms in a chain are skipped all the way up). Outlets are numbered from 1 for the
// user (outlet k of SplitterType::outlet_directions is "outlet k+1", the number moulded on the part).
#pragma once

#include <numbers>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/device/device_layout.h"
#include "core/device/plan.h"
#include "core/rig/skeleton.h"

namespace tangible {

struct AssemblyStep {
  int part = -1;             // index into Plan::parts (never a phantom)
  int parent_part = -1;      // physical part it plugs into (index into Plan::parts); -1 for the base
  int parent_outlet = 0;     // 0-based outlet of parent_part (0 for a joint's only outlet)
  std::string label;         // "J3"
  std::string parent_label;  // "S1", "" for the base
  std::string kind_name;     // "joint", "5-way splitter", ...
  std::string bone;          // joints: name of the bone it drives ("" when unknown); splitters: the node
  std::string text;          // "Plug joint J3 into outlet 2 of splitter S1 (H)."
  bool set_rest = false;     // joints: the rest angles differ from zero by more than the tolerance
  JointAngles rest;          // joints: rest angles (radians)
  std::string rest_text;     // "Set J3 to its rest pose: bend A to 35°, ..." ("" when !set_rest)
};

struct BillLine {
  std::string kind_name;            // "joint", "5-way splitter", ...
  int count = 0;                    // parts of this kind in the device
  int in_kit = 0;                   // how many the kit holds
  std::vector<std::string> labels;  // in step order
};

struct AssemblyInstructions {
  std::vector<AssemblyStep> steps;  // one per physical part, parents before children
  std::vector<BillLine> bill;       // joints first, then each splitter type of the kit in order
  int phantom_count = 0;            // phantom splitters left out
};

struct AssemblyOptions {
  double rest_tolerance = 1.0 * std::numbers::pi / 180.0;  // radians: smaller angles are "0"
  // #J names to call the skeleton's bones by in the steps (e.g. readable_bone_names); empty: its own names.
  std::vector<std::string> bone_names;
};

// `plan` obeys validate_plan (core/device/plan.h; io::read_plan and the reduction guarantee it). `skeleton`
// may be null; when given, steps name the bones their joints drive, and a part naming a joint the skeleton
// does not have is an error.
Result<AssemblyInstructions> assembly_steps(const Plan& plan, const Skeleton* skeleton = nullptr,
                                            const AssemblyOptions& options = {});

// "joint", or "<type name> splitter" ("phantom splitter" for phantoms).
std::string part_kind_name(const Plan& plan, int part);

}  // namespace tangible
