// splitter_candidates: where the device branches and which splitters could sit there (paper §3.2).
//
// A device branching node is a joint with two or more child subtrees that hold driven bones. For each
// such node, each kit splitter type and each injective assignment of two or more branches to outlets,
// the splitter's orientation comes from Kabsch over the matched outlets: restricted to twists about
// the inlet when the feeding part's +x is fixed (rigid plug), otherwise a full rotation, with the inlet
// axis pulled towards the incoming bone as one more weighted pair (BranchingNode::free_orientation);
// candidates whose matched outlets are
// more than `max_angle` off their branches are dropped, and per covered branch set only the best
// geometric fit is kept (lowest mean angle). Phantom candidates (one outlet, unlimited) continue a
// single branch without a physical splitter.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/reduction/bone_frames.h"
#include "core/device/kit.h"
#include "core/rig/skeleton.h"

namespace tangible {

struct BranchingNode {
  int joint = -1;             // skeleton joint where the branches meet
  std::vector<int> branches;  // child joints whose subtrees hold driven bones
  std::vector<std::vector<int>>
      branch_joints;                        // driven bones of each branch, down to the next branching node
  std::vector<Eigen::Vector3d> directions;  // unit direction of each branch in the inlet frame (bind)
  Eigen::Quaterniond inlet_frame = Eigen::Quaterniond::Identity();  // world frame the splitter plugs into
  int inlet_joint = -1;    // driven joint whose outlet feeds it; -1: the device root frame
  int parent = -1;         // enclosing branching node (index), -1 at the top
  int parent_branch = -1;  // branch of `parent` that leads here
  // Whether the splitter may take any orientation: true when the base feeds it (inlet_joint -1) or the
  // joint at the node itself does (that joint's part frame is then chosen to carry the splitter, so it
  // plugs in rigidly along +x); false when undriven bones lie between the feeding joint and the node
  // (the splitter then only twists about the feeding part's +x).
  bool free_orientation = false;
  // Unit direction the inlet should follow, inlet frame: the incoming segment (parent joint -> node)
  // when the joint at the node feeds the splitter; zero when nothing pulls it (base, or a zero segment).
  Eigen::Vector3d incoming = Eigen::Vector3d::Zero();
};

// Inputs: skeleton, frames; driven #J flags; device_root: root joint of the device tree.
std::vector<BranchingNode> find_branching_nodes(const Skeleton& skeleton, const BoneFrames& frames,
                                                const std::vector<uint8_t>& driven, int device_root);

struct SplitterCandidate {
  int node = -1;                      // index into the branching nodes
  int type = -1;                      // kit splitter type, -1 = phantom
  std::vector<int> outlet_of_branch;  // per branch of the node: outlet index, or -1 (not covered)
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // splitter frame in the inlet frame
  double max_angle = 0.0, mean_angle = 0.0;                         // radians, over matched outlets
  double gain = 0.0;  // error reduction of the covered branches (splitter_assignment)
  int covered() const;
};

// max_angle in radians (the paper: 60 degrees).
std::vector<SplitterCandidate> splitter_candidates(const std::vector<BranchingNode>& nodes, const Kit& kit,
                                                   double max_angle);

}  // namespace tangible
