// morph_group_header: the mesh-instance part of reading blend shapes (internal to io/, used by gltf_mesh.cpp).
// The primitive part, read_morph_targets, is a primitive stage (gltf_primitive.h); both live in
// gltf_primitive_morph.cpp.
#pragma once

#include <string>
#include <vector>

#include "core/rig/morph_targets.h"
#include "io/gltf_document.h"

namespace tangible::io {

// The MorphGroup of the mesh instanced by node `node`, whose primitives have `target_count` targets each:
// its name (the node's, else the mesh's, else "mesh<N>"), gltf_node, target names (mesh.extras.targetNames,
// else "<group name> <k>") and default weights (node.weights, else mesh.weights, else 0). The vertex range
// and deltas are left for the mesh stage. targetNames or weights of the wrong length or type give a warning
// naming the file and the element (appended to `warnings`) and fall back.
MorphGroup morph_group_header(const GltfDocument& doc, int node, int target_count,
                              std::vector<std::string>& warnings);

}  // namespace tangible::io
