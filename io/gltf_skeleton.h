// import_gltf_skeleton: the skeleton stage of the importer (internal to io/). Builds the core Skeleton
// (joints = union of skin joints, parents first; local bind and default transforms) and the per-node
// matrices the mesh and clip stages need. A file without a skin but with morph targets is in morph mode
// (rig.report.morph_only): the joints are the nodes whose meshes have targets and their ancestors, bound at
// their default world matrices. Conventions in docs/import.md.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/StdVector>

#include "core/rig/rig.h"
#include "io/gltf_document.h"

namespace tangible::io {

using Matrix4dList = std::vector<Eigen::Matrix4d, Eigen::aligned_allocator<Eigen::Matrix4d>>;

// What the skeleton stage learnt about the file, for the later stages. Matrices are 4x4, scene frame.
struct GltfRigFrames {
  Matrix4dList default_local;  // #nodes node default transform (matrix or T*R*S)
  Matrix4dList default_world;  // #nodes FK of default_local from the parentless nodes
  Matrix4dList bind_world;     // #nodes joints: C * inverse(IBM); others: bind_world(parent) * default_local
  Matrix4dList skin_space;     // #skins C = default world of the skin's lowest-numbered mesh node (identity
                               // when none, or when the IBMs are in the scene frame: they put more joints
                               // at their default world matrix without C than with it)
  std::vector<int> node_joint; // #nodes joint index in the Skeleton, or -1
  // #joints: the fixed transform of the non-joint nodes between a joint and its parent joint (identity when
  // the parent node is the parent joint or the joint is a root). Clips are resolved through it.
  Matrix4dList fold;
  double bind_diagonal = 0.0;  // diagonal of the box of the joints' world bind positions, file units
};

// Fills rig.skeleton (deforming left all 0) and the bind-vs-default part of rig.report.
Status import_gltf_skeleton(const GltfDocument& doc, Rig& rig, GltfRigFrames& frames);

}  // namespace tangible::io
