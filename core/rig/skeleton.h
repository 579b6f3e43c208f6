// Skeleton: the joint hierarchy of a rigged character, as plain data.
//
// Joints are the union of the file's skin joints, ordered so that a parent always comes before its
// children (parents[i] < i). Nodes between joints that are not joints themselves are folded into the
// child's local transforms; non-joint ancestors of a root joint are kept as one fixed matrix per root
// (root_parent_world). Frames:
//   local   = relative to the parent joint (roots: relative to root_parent_world);
//   world   = scene space (glTF: metres, +Y up, right-handed).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/rig/transform.h"

namespace tangible {

struct Skeleton {
  // All vectors have one entry per joint (#J).
  std::vector<std::string> names;     // node name, or "node<N>" when unnamed
  std::vector<int> parents;           // parent joint index, -1 for a root; parents[i] < i
  std::vector<int> gltf_nodes;        // glTF node index of each joint
  std::vector<Trs> bind_local;        // local bind transform (from the inverse bind matrices)
  std::vector<Trs> default_local;     // local transform from the nodes' default TRS (the "rest" of clips)
  std::vector<Eigen::Matrix4d> root_parent_world;  // world matrix above a root (identity for non-roots)
  std::vector<uint8_t> deforming;     // 1 when a vertex depends on the joint (skin weight > 0 or rigid
                                      // mesh below it); 0 for control bones (IK targets, poles, helpers)

  int joint_count() const { return static_cast<int>(parents.size()); }
  // Index of the first joint named `name`, or -1.
  int find_name(const std::string& name) const;
  std::vector<int> roots() const;
  // Children of every joint, in joint order.
  std::vector<std::vector<int>> children() const;
};

}  // namespace tangible
