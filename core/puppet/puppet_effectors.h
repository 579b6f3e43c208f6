// puppet_effectors: the ends of the device's chains, where the mouse puppet's reach handles sit (issue 14).
//
// Definition, from the plan's tree (docs/user-guide.md, "No device? Pose with the mouse"):
//   * a chain ends at a joint part with no joint part below it in the plan (a leaf of the device);
//   * the chain is that part and the joint parts above it, up to (not including) the next physical splitter,
//     or up to the base (phantom splitters are stand-ins, not parts: they do not end a chain);
//   * its effector is the tip of the chain's last bone: of the skeleton joints below (or at) the bone the
//     leaf part drives, the deforming one farthest from that bone's origin in the bind pose (hand or
//     finger tip, foot, head top, tail tip). A bone with nothing below it is its own tip.
#pragma once

#include <string>
#include <vector>

#include "core/device/plan.h"
#include "core/rig/skeleton.h"

namespace tangible {

struct PuppetEffector {
  std::string name;              // "J3 tail_tip": the leaf part's label and the tip joint's name
  int part = -1;                 // index into Plan::parts of the chain's leaf joint part
  int joint = -1;                // skeleton joint at the tip (the effector point is its world origin)
  std::vector<int> chain_parts;  // Plan::parts indices of the chain's joint parts, leaf first
  std::vector<int> chain_bones;  // the skeleton joints they drive, same order
};

// One effector per leaf joint part, in plan order. Parts whose joint is outside the skeleton are skipped
// (validate_plan rejects them anyway).
std::vector<PuppetEffector> puppet_effectors(const Plan& plan, const Skeleton& skeleton);

}  // namespace tangible
