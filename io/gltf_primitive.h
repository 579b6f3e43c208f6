// The primitive stages of the mesh stage (internal to io/, used by gltf_mesh.cpp and its tests).
// import_gltf_meshes builds one PrimitiveSource per primitive and runs the stages on it, each filling its
// part of PrimitiveVertices:
//   check_positions -> read_skin_weights | rigid_weights -> read_triangles -> read_positions -> read_normals
//   -> read_morph_targets
// A new attribute group (texture coordinates, colours, morph targets) is one more stage: a function taking
// the PrimitiveSource (and placement when it has a frame) and filling its own fields of PrimitiveVertices.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/rig/rig.h"
#include "io/gltf_accessor.h"
#include "io/gltf_document.h"
#include "io/gltf_skeleton.h"

namespace tangible::io {

using JointRow = std::array<uint16_t, kMaxInfluences>;
using WeightRow = std::array<float, kMaxInfluences>;

struct MeshCounters {
  int skipped_primitives = 0;  // points and lines
  int extra_influences = 0;  // vertices with more than kMaxInfluences non-zero weights
  // Weight repair (gltf_skin_weights.h): rows with some NaN entries; rows with no usable weight, by rule.
  int partial_nan_weights = 0;
  int weights_by_edges = 0, weights_by_distance = 0, weights_to_node_joint = 0;
};

// The primitive being read: where it is in the file and how it joins the rig. Built once by
// read_primitive, read by every stage. Stages are declared below.
struct PrimitiveSource {
  const GltfDocument& doc;
  const GltfRigFrames& frames;
  int node_index = -1;
  int primitive_index = -1;
  int rigid_joint = -1;  // joint a rigid mesh follows; -1: skinned (the node has a skin)
  int mode = TINYGLTF_MODE_TRIANGLES;
  std::string path;         // "meshes/<m>/primitives/<p>": the JSON path in messages
  size_t vertex_count = 0;  // POSITION's element count, set by check_positions

  const tinygltf::Node& node() const { return doc.model.nodes[node_index]; }
  const tinygltf::Mesh& mesh() const { return doc.model.meshes[node().mesh]; }
  const tinygltf::Primitive& primitive() const { return mesh().primitives[primitive_index]; }
  bool skinned() const { return rigid_joint < 0; }
  // Accessor index of an attribute, -1 if the primitive has none.
  int attribute(const std::string& name) const {
    const auto& a = primitive().attributes;
    auto it = a.find(name);
    return it == a.end() ? -1 : it->second;
  }
  std::string attribute_path(const std::string& name) const { return path + "/attributes/" + name; }
  Error error(const std::string& what) const { return Error{doc.filename + ": " + what}; }
  // An attribute must have one element per vertex.
  Status check_vertex_count(int accessor, const std::string& user) const {
    const size_t n = doc.model.accessors[accessor].count;
    if (n != vertex_count)
      return error(accessor_name(accessor, user) + ": has " + std::to_string(n) +
                   " elements but POSITION has " + std::to_string(vertex_count));
    return {};
  }
};

// How a primitive's local coordinates go to world bind space: skinned vertices by the skin space C, rigid
// ones by the node's bind world matrix.
struct PrimitivePlacement {
  Eigen::Matrix3d linear;
  Eigen::Vector3d offset;
  Eigen::Matrix3d normal_matrix;  // inverse transpose of linear
  bool mirrors = false;           // det(linear) < 0: the winding flips
};

// What one primitive contributes, in its own vertex numbering 0..vertex_count-1 (world bind space).
struct PrimitiveVertices {
  std::vector<Eigen::Vector3f> positions, normals;
  std::vector<JointRow> joints;
  std::vector<WeightRow> weights;
  std::vector<uint32_t> triangles;  // 3 per triangle, front faces counter-clockwise after placement
  // Morph targets (read_morph_targets): #T entries of #vertices rows each, world bind space. A target's
  // normal deltas are empty when the primitive gives it no NORMAL.
  std::vector<std::vector<Eigen::Vector3f>> morph_positions, morph_normals;
};

// Triangle list (local vertex numbers) from a primitive's elements (indices or 0..n-1) and its mode
// (TINYGLTF_MODE_TRIANGLES, _STRIP or _FAN; other modes give none).
std::vector<uint32_t> triangulate_elements(const std::vector<uint32_t>& elements, int mode);

// POSITION exists and has a usable format; sets src.vertex_count.
Status check_positions(PrimitiveSource& src);

// Skinned primitive (src.skinned()): the rows of read_skin_weight_rows (gltf_skin_weights.h: the rules
// and the repair) in rig joint numbers; fills out.joints and out.weights (#vertices rows), marks the
// weighted joints as deforming, counts renormalised rows in rig.report and repairs in counters.
Status read_skin_weights(const PrimitiveSource& src, Rig& rig, MeshCounters& counters,
                         PrimitiveVertices& out);

// Rigid primitive: every vertex on src.rigid_joint with weight 1.
void rigid_weights(const PrimitiveSource& src, Rig& rig, PrimitiveVertices& out);

// How src's coordinates go to world bind space.
PrimitivePlacement primitive_placement(const PrimitiveSource& src);

// Indices (or 0..n-1) in range, triangulated by src.mode; fills out.triangles.
Status read_triangles(const PrimitiveSource& src, const PrimitivePlacement& place, PrimitiveVertices& out);

// Fills out.positions (world bind space).
Status read_positions(const PrimitiveSource& src, const PrimitivePlacement& place, PrimitiveVertices& out);

// Fills out.normals (unit, world bind space); missing or degenerate ones are computed from out.positions and
// out.triangles (counted in rig.report.computed_normals).
Status read_normals(const PrimitiveSource& src, const PrimitivePlacement& place, Rig& rig,
                    PrimitiveVertices& out);

// Morph targets (io/gltf_primitive_morph.cpp): per target its POSITION deltas (VEC3; float, or byte/short as
// KHR_mesh_quantization allows; sparse accessors included) by the placement's linear part, and its NORMAL
// deltas by the normal matrix, scaled like the vertex's normal before it was made unit (so that base +
// w * delta, renormalised, is the placed morphed normal). Each accessor must have #vertices elements;
// TANGENT deltas are not read. Fills out.morph_positions and out.morph_normals.
Status read_morph_targets(const PrimitiveSource& src, const PrimitivePlacement& place, PrimitiveVertices& out);

}  // namespace tangible::io
