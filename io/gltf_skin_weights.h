// read_skin_weight_rows: the skin weights of one skinned primitive as Tangible uses them, for the importer
// (io/gltf_mesh.cpp, via read_skin_weights in gltf_primitive.h) and for an export that writes what the
// importer repaired. The rules (docs/import.md, "Influences" and "Weight repair"):
//   - all JOINTS_n / WEIGHTS_n sets; weights <= 0 and NaN entries are unused; the kMaxInfluences largest
//     kept; each row renormalised to sum 1 (rows off 1 by more than 1e-4 are counted);
//   - a row with some NaN entries is renormalised over its finite ones (counted as partial_nan);
//   - a row with no usable weight (all NaN or all zero) takes the row of its nearest properly weighted
//     vertex of the same primitive: nearest by mesh edges (fewest edges; ties: shortest distance), else,
//     when no edge path leads to one, by straight distance; with no weighted vertex at all, weight 1 on the
//     joint at or above the mesh node, else on the skin's first joint;
//   - infinite weights and joint indices out of range (under a weight > 0) are errors.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/rig/skinned_mesh.h"
#include "io/gltf_document.h"

namespace tangible::io {

struct SkinWeightRows {
  std::vector<std::array<uint16_t, kMaxInfluences>> joints;  // #vertices: indices into the skin's joints
  std::vector<std::array<float, kMaxInfluences>> weights;    // #vertices: >= 0, each row sums to 1
  std::vector<uint8_t> weighted;  // #skin joints: 1 if some row has a weight > 0 on it (after repair)
  int renormalised = 0;           // rows whose sum was off 1 by more than 1e-4 (repaired rows included)
  int extra_influences = 0;       // rows with more than kMaxInfluences weights > 0
  int partial_nan = 0;            // rows with some NaN entries (renormalised over the finite ones)
  int by_edges = 0;               // rows with no usable weight, repaired from a neighbour by mesh edges
  int by_distance = 0;            // ... from the nearest weighted vertex by distance
  int to_node_joint = 0;          // ... bound rigidly (no weighted vertex in the primitive)
  int repaired() const { return by_edges + by_distance + to_node_joint; }
};

// `node_index`: a node with a mesh and a skin; `primitive_index` into its mesh. Errors name the file and the
// accessor. The primitive's accessors must have passed validate_gltf_contents (or be read by it first).
Result<SkinWeightRows> read_skin_weight_rows(const GltfDocument& doc, int node_index, int primitive_index);

}  // namespace tangible::io
