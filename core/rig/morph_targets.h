// Morph targets (blend shapes) as plain data: per-vertex position and normal offsets that a weight in [0, 1]
// (glTF allows any real) adds to the bind-pose mesh before skinning (glTF 2.0 §3.7.2.2: morphed = base +
// sum_k w_k * delta_k; skinning then applies to the morphed vertex).
//
// One MorphGroup per glTF mesh instance whose primitives have targets (a node with a mesh: all primitives
// of a glTF mesh share the same targets and the node's weights). The group's vertices are a contiguous
// range of SkinnedMesh rows, since the importer appends a mesh instance's primitives one after the other.
// The rig's morph channels are the groups' targets in order: channel m of the rig is target k of group g
// with m = first_channel(g) + k. Pose::weights uses that numbering; a clip's WeightTrack (clip.h) animates one group.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace tangible {

struct MorphTarget {
  // From the glTF mesh's extras.targetNames when present, else "<group name> <k>"; unique within a group.
  std::string name;
  // #n rows each, n = MorphGroup::vertex_count; row i belongs to SkinnedMesh vertex first_vertex + i.
  // Offsets in world bind space (the same frame as SkinnedMesh::positions: the importer transforms them by
  // the linear part of the mesh node's bind-time world matrix), metres.
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> position_deltas;
  // World bind space; 0 rows when the target has no NORMAL offsets. Morphed normals are renormalised.
  Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor> normal_deltas;
};

struct MorphGroup {
  std::string name;         // the glTF node's name (else its mesh's name, else "mesh<N>"), for display
  int gltf_node = -1;       // the node that instances the mesh (weights channels target it); -1: generated
  int first_vertex = 0;     // into SkinnedMesh rows
  int vertex_count = 0;     // rows of every target's deltas
  std::vector<MorphTarget> targets;   // #T >= 1
  std::vector<float> default_weights; // #T: node.weights, else mesh.weights, else 0
};

// Number of morph channels (all groups' targets) and the first channel of each group.
int morph_channel_count(const std::vector<MorphGroup>& groups);
int first_morph_channel(const std::vector<MorphGroup>& groups, int group);

// The default weights of every channel, #M.
std::vector<float> default_morph_weights(const std::vector<MorphGroup>& groups);

}  // namespace tangible
