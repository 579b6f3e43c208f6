// export_gltf: writes a core Rig (skeleton, skinned mesh, clips) as glTF 2.0: a binary .glb with one BIN
// chunk, or a .gltf with its buffer in a .bin file beside it (same stem). Used for the generated demo
// creatures; build_rig_gltf is also the content of a take export when the character has no file
// (gltf_animation_export.h adds takes to a character's file). Written by the one writer, gltf_write.h.
//
// What is written:
//   - one node per joint, with the joint's default_local as node TRS (the rest of clips), children in
//     joint order; a root whose root_parent_world is not the identity gets a parent node with that matrix;
//   - one skin over all joints, inverse bind matrices = inverse of the world bind matrices (bind_local);
//   - mesh nodes (scene roots, no transform, all with the one skin) with one primitive per MeshPart and a
//     material each (baseColorFactor = MeshPart::base_color). Each primitive holds only the vertices its
//     triangles use, in ascending index order (a vertex shared by two parts is written twice). Attributes
//     POSITION, NORMAL, JOINTS_0/WEIGHTS_0 and JOINTS_1/WEIGHTS_1 when any vertex uses influences 5..8;
//   - blend shapes: one mesh (and node, named after the group) per MorphGroup, holding the parts whose
//     triangles use the group's vertices (a part may not use two groups), and one mesh per run of
//     consecutive parts outside every group ("body", "body_1", ...); meshes in the order of the first
//     vertex they use, so that import_gltf gives vertices and groups back in order and the morphed nodes
//     come in group order. A group's mesh has per primitive `targets` (POSITION deltas with min/max, NORMAL
//     deltas when the target and the mesh have normals; a vertex of the part outside the group gets zero),
//     `weights` = the default weights and `extras.targetNames`. Deltas are in the mesh node's frame, which
//     is world bind space (the node has no transform);
//   - one animation per clip with at least one track (or weight track, when the mesh is written); rotations
//     are normalised and sign-aligned key to key so that LINEAR interpolation takes the short way; a weight
//     track is a "weights" channel on its group's node (#K x #T values, times 3 for CUBICSPLINE).
// The bytes depend only on the rig and the options (sorted JSON keys, shortest round-trip numbers).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/rig/rig.h"
#include "io/gltf_builder.h"

namespace tangible::io {

struct ExportOptions {
  std::string generator = "Tangible";  // asset.generator
  std::string copyright;               // asset.copyright, omitted when empty
  bool write_mesh = true;              // false: skeleton and clips only (a take without its character)
  bool write_clips = true;
};

// The glTF of `rig` before it is written (for exports that add to it). `name` is used in messages.
Result<GltfBuilder> build_rig_gltf(const Rig& rig, const std::string& name,
                                   const ExportOptions& options = {});

// Writes `rig` to `path`; the format follows the extension (.glb or .gltf, case-insensitive).
// Errors name the file and the element, e.g. "take.glb: clips/2 (walk) tracks/5: times are not
// strictly increasing at key 3".
Status export_gltf(const Rig& rig, const std::string& path, const ExportOptions& options = {});

// The .glb bytes export_gltf would write (for tests and in-memory use). `name` is used in messages.
Result<std::vector<uint8_t>> export_glb_bytes(const Rig& rig, const std::string& name,
                                              const ExportOptions& options = {});

}  // namespace tangible::io
