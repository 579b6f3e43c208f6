// import_gltf_meshes: the mesh stage of the importer (internal to io/). Every node with a mesh in the file
// contributes: skinned meshes (node with a skin) in world bind space C * v, C = the skin's space
// (GltfRigFrames::skin_space); rigid meshes below a joint placed at their bind world matrix with weight 1
// on the nearest joint at or above them. Marks deforming joints (weight > 0, or a rigid mesh). Blend shapes:
// one MorphGroup per mesh node whose primitives have targets (SkinnedMesh::morphs, in node order, each over
// the contiguous rows of that node's primitives), deltas placed like the vertices (gltf_primitive.h
// read_morph_targets). Without options.load_mesh the groups are still made (names, default weights, so that
// weight tracks and sample poses keep their numbering) with no vertices.
#pragma once

#include "core/rig/rig.h"
#include "io/gltf_document.h"
#include "io/gltf_import.h"
#include "io/gltf_skeleton.h"

namespace tangible::io {

// Needs rig.skeleton and frames; fills rig.mesh (unless !options.load_mesh), rig.skeleton.deforming and
// the mesh counters and notes of rig.report.
Status import_gltf_meshes(const GltfDocument& doc, const GltfRigFrames& frames, const ImportOptions& options, Rig& rig);

}  // namespace tangible::io
