// splitter_candidates: where the device branches and which splitters could sit there (paper §3.2).
//
// A device branching node is a joint with two or more child subtrees that hold driven bones. For each
// such node, each kit splitter type and each injective assignment of two or more branches to outlets,
// the splitter's orientation comes from Kabsch restricted to twists about the inlet (the inlet is
// mapped onto the feeding part's +x, as a rigid plug demands); candidates whose matched outlets are
// more than `max_angle` off their branches are dropped, and per covered branch set only the best
// geometric fit is kept (lowest mean angle). Phantom candidates (one outlet, unlimited) continue a
// single branch without a physical splitter.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/bone_frames.h"
#include "core/kit.h"
#include "core/skeleton.h"

namespace tangible {

struct BranchingNode {
  int joint = -1;                               // skeleton joint where the branches meet
  std::vector<int> branches;                    // child joints whose subtrees hold driven bones
  std::vector<std::vector<int>> branch_joints;  // driven bones of each branch, down to the next branching node
  std::vector<Eigen::Vector3d> directions;      // unit direction of each branch in the inlet frame (bind)
  Eigen::Quaterniond inlet_frame = Eigen::Quaterniond::Identity();  // world frame the splitter plugs into
  int inlet_joint = -1;                         // driven joint whose outlet feeds it; -1: the device root frame
  int parent = -1;                              // enclosing branching node (index), -1 at the top
  int parent_branch = -1;                       // branch of `parent` that leads here
};

// Inputs: skeleton, frames; driven #J flags; device_root: root joint of the device tree.
std::vector<BranchingNode> find_branching_nodes(const Skeleton& skeleton, const BoneFrames& frames,
                                                const std::vector<uint8_t>& driven, int device_root);

struct SplitterCandidate {
  int node = -1;                       // index into the branching nodes
  int type = -1;                       // kit splitter type, -1 = phantom
  std::vector<int> outlet_of_branch;   // per branch of the node: outlet index, or -1 (not covered)
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // splitter frame in the inlet frame
  double max_angle = 0.0, mean_angle = 0.0;  // radians, over matched outlets
  double gain = 0.0;                   // error reduction of the covered branches (splitter_assignment)
  int covered() const;
};

// max_angle in radians (the paper: 60 degrees).
std::vector<SplitterCandidate> splitter_candidates(const std::vector<BranchingNode>& nodes, const Kit& kit,
                                                   double max_angle);

}  // namespace tangible
